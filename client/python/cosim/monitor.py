"""The live monitor as a class: `for frame in cosim.Monitor(endpoint): ...`.

Subscribes to a running orchestrator's monitor endpoint (scripts/cosim run
--monitor E) with pyzmq and yields each frame as a `Sample`: the step, times,
speed, the fluid's and grains' diagnostics, the probes by name, and, when the
frame carries them, the field and the grains as numpy arrays. A subscriber
never slows the run: frames it is too slow for are dropped by the publisher.
"""
import glob
import importlib
import os
import sys

import numpy as np

DEFAULT_ENDPOINT = "tcp://127.0.0.1:5570"
_HERE = os.path.dirname(os.path.abspath(__file__))


def _wire_module(proto_dir=None):
    """cosim_pb2 (the wire messages, generated from proto/cosim.proto): the
    copy installed with this package, or one in proto_dir, $COSIM_PYTHON_PROTO
    or a build folder of the repository this package sits in."""
    try:
        return importlib.import_module("cosim._wire.cosim_pb2")
    except ImportError:
        pass
    repo = os.path.dirname(os.path.dirname(os.path.dirname(_HERE)))
    candidates = [proto_dir, os.environ.get("COSIM_PYTHON_PROTO"),
                  os.path.join(repo, "build", "client", "python")]
    candidates += sorted(glob.glob(os.path.join(repo, "build*", "client", "python")))
    for directory in candidates:
        if directory and os.path.isfile(os.path.join(directory, "cosim_pb2.py")):
            if directory not in sys.path:
                sys.path.insert(0, directory)
            return importlib.import_module("cosim_pb2")
    raise ImportError("cosim.Monitor: the wire module cosim_pb2 was not found: install the "
                      "package with protoc present (protobuf-compiler), build the project "
                      "(scripts/build), or give proto_dir=BUILD/client/python")


class Sample:
    """One monitor frame, decoded. `frame` is the protobuf message itself."""

    def __init__(self, frame):
        self.frame = frame
        self.step = frame.step
        self.total_steps = frame.total_steps
        self.t = frame.t
        self.T = frame.T_nondimensional
        self.steps_per_second = frame.steps_per_second
        self.eta_seconds = frame.eta_seconds
        self.final = frame.final
        self.status = frame.status if frame.final else "running"
        self.reason = frame.reason
        self.probes = {p.name: p.value for p in frame.probes}
        self.mass_drift = frame.mass_drift if frame.has_fluid else None
        self.peak_mach = frame.peak_mach if frame.has_fluid else None
        self.grain_kinetic_energy = frame.grain_kinetic_energy if frame.has_grains else None
        self.grains = None
        if frame.has_grains and len(frame.grain_x):
            self.grains = {"x": np.array(frame.grain_x), "y": np.array(frame.grain_y),
                           "r": np.array(frame.grain_radius)}
        # The field as sampled for viewers: fill fraction (from its 8-bit
        # form) and cell type codes, row 0 at the bed, and the sample spacing.
        self.field = None
        if frame.has_fluid and frame.HasField("field"):
            field = frame.field
            shape = (field.ny, field.nx)
            self.field = {"nx": field.nx, "ny": field.ny, "dx": field.dx}
            if len(field.fill) == field.nx * field.ny:
                self.field["fill"] = np.frombuffer(field.fill, np.uint8).reshape(shape) / 255.0
            if len(field.type) == field.nx * field.ny:
                self.field["type"] = np.frombuffer(field.type, np.uint8).reshape(shape)

    def __repr__(self):
        return (f"Sample(step={self.step}/{self.total_steps}, T={self.T:.4f}, "
                f"status={self.status!r})")


class MonitorTimeout(TimeoutError):
    """No frame came within the timeout."""


class Monitor:
    """Frames of a live run, as an iterator of Samples:

        for sample in cosim.Monitor("tcp://127.0.0.1:5570", timeout=10):
            print(sample.step, sample.probes)

    The iteration ends after the run's last frame (sample.final) or after
    `count` frames; `timeout` seconds without a frame raise MonitorTimeout.
    server_key: the run's CURVE public key (Z85 text, or a file holding it)
    for a stream published with orchestrator --monitor-key."""

    def __init__(self, endpoint=DEFAULT_ENDPOINT, timeout=None, count=None, server_key=None,
                 proto_dir=None):
        self.endpoint = endpoint
        self.timeout = timeout
        self.count = count
        self._wire = _wire_module(proto_dir)
        import zmq
        self._zmq = zmq
        self._context = zmq.Context()
        self._socket = self._context.socket(zmq.SUB)
        self._socket.setsockopt(zmq.RCVHWM, 4)
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.setsockopt(zmq.SUBSCRIBE, b"")
        if server_key:
            key = server_key
            if len(key) != 40 and os.path.isfile(key):
                with open(key) as stream:
                    key = stream.readline().strip()
            public, secret = zmq.curve_keypair()  # this viewer's own, fresh each time
            self._socket.curve_serverkey = key.encode()
            self._socket.curve_publickey = public
            self._socket.curve_secretkey = secret
        self._socket.connect(endpoint)
        self._poller = zmq.Poller()
        self._poller.register(self._socket, zmq.POLLIN)
        self.frames = 0

    def receive(self, timeout=None):
        """The next Sample; MonitorTimeout after `timeout` s (None: wait)."""
        timeout = self.timeout if timeout is None else timeout
        if not self._poller.poll(int(timeout * 1000) if timeout else None):
            raise MonitorTimeout(f"no frame from {self.endpoint} for {timeout:g} s")
        frame = self._wire.MonitorFrame()
        frame.ParseFromString(self._socket.recv())
        self.frames += 1
        return Sample(frame)

    def __iter__(self):
        while True:
            sample = self.receive()
            yield sample
            if sample.final or (self.count and self.frames >= self.count):
                return

    def close(self):
        if self._socket is not None:
            self._socket.close()
            self._context.term()
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001 (interpreter shutdown)
            pass
