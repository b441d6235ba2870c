#!/usr/bin/python3
"""Prints a running co-simulation's monitoring frames, one line per frame.

A short example of pulling live data into Python (a notebook, a script):
subscribe to the orchestrator's PUB endpoint with pyzmq and decode each
message as a cosim.wire.MonitorFrame with the module protoc generates from
proto/cosim.proto at build time (build/client/python/cosim_pb2.py).

    /usr/bin/python3 client/python/cosim_watch.py [ENDPOINT] [--count N] [--timeout S]

Each line starts with the frame's step; the last frame of a run says how it
ended. Uses Debian's python3-zmq and python3-protobuf.
"""
import argparse
import glob
import os
import sys

DEFAULT_ENDPOINT = "tcp://127.0.0.1:5570"
HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def import_wire_module(proto_dir):
    """cosim_pb2 from --proto-dir, $COSIM_PYTHON_PROTO or a build folder."""
    candidates = [proto_dir, os.environ.get("COSIM_PYTHON_PROTO")]
    candidates += [os.path.join(REPO, "build", "client", "python")]
    candidates += sorted(glob.glob(os.path.join(REPO, "build*", "client", "python")))
    for directory in candidates:
        if directory and os.path.isfile(os.path.join(directory, "cosim_pb2.py")):
            sys.path.insert(0, directory)
            import cosim_pb2  # noqa: E402 (found at run time)
            return cosim_pb2
    sys.exit("cosim_watch: cosim_pb2.py not found; build the project (scripts/build) "
             "or give --proto-dir BUILD/client/python")


def describe(frame):
    parts = [f"{frame.step}", f"of {frame.total_steps}", f"T={frame.T_nondimensional:.4f}",
             f"t={frame.t:.6g}s", f"{frame.steps_per_second:.0f} steps/s",
             f"eta={frame.eta_seconds:.1f}s"]
    if frame.has_fluid:
        parts.append(f"mass_drift={frame.mass_drift:.2e} Ma={frame.peak_mach:.3f}")
        if frame.HasField("field"):
            parts.append(f"field={frame.field.nx}x{frame.field.ny}")
    if frame.has_grains:
        parts.append(f"grains={len(frame.grain_x)} KE={frame.grain_kinetic_energy:.3g}J/m")
    parts += [f"{p.name}={p.value:.6g}" for p in frame.probes]
    if frame.final:
        parts.append(f"END {frame.status}" + (f": {frame.reason}" if frame.reason else ""))
    return " ".join(parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("endpoint", nargs="?", default=DEFAULT_ENDPOINT)
    parser.add_argument("--count", type=int, default=0, help="stop after N frames")
    parser.add_argument("--timeout", type=float, default=0,
                        help="stop after S seconds without a frame (exit code 4)")
    parser.add_argument("--proto-dir", help="folder holding the generated cosim_pb2.py")
    parser.add_argument("--server-key",
                        help="the run's CURVE public key (Z85, or a file holding it), for runs "
                             "published with orchestrator --monitor-key")
    args = parser.parse_args()

    wire = import_wire_module(args.proto_dir)
    import zmq

    context = zmq.Context()
    socket = context.socket(zmq.SUB)
    socket.setsockopt(zmq.RCVHWM, 4)
    socket.setsockopt(zmq.LINGER, 0)
    socket.setsockopt(zmq.SUBSCRIBE, b"")
    if args.server_key:
        key = args.server_key
        if len(key) != 40 and os.path.isfile(key):
            key = open(key).readline().strip()
        public, secret = zmq.curve_keypair()  # this viewer's own, fresh each time
        socket.curve_serverkey = key.encode()
        socket.curve_publickey = public
        socket.curve_secretkey = secret
    socket.connect(args.endpoint)
    poller = zmq.Poller()
    poller.register(socket, zmq.POLLIN)
    frames = 0
    try:
        while True:
            timeout_ms = int(args.timeout * 1000) if args.timeout > 0 else None
            if not poller.poll(timeout_ms):
                print(f"cosim_watch: no frame for {args.timeout:g} s", file=sys.stderr)
                return 4
            frame = wire.MonitorFrame()
            frame.ParseFromString(socket.recv())
            print(describe(frame), flush=True)
            frames += 1
            if frame.final:
                return 0 if frame.status == "completed" else 3
            if args.count and frames >= args.count:
                return 0
    except KeyboardInterrupt:
        return 0
    finally:
        socket.close()
        context.term()


if __name__ == "__main__":
    sys.exit(main())
