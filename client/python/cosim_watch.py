#!/usr/bin/python3
"""Prints a running co-simulation's monitoring frames, one line per frame.

A short example of the cosim package's live monitor (cosim.Monitor, in
client/python/cosim/): subscribe to the orchestrator's PUB endpoint and get
each frame as a decoded sample, in a notebook or a script.

    /usr/bin/python3 client/python/cosim_watch.py [ENDPOINT] [--count N] [--timeout S]

Each line starts with the frame's step; the last frame of a run says how it
ended. Uses Debian's python3-zmq and python3-protobuf, and the wire module
that the build generates (build/client/python/cosim_pb2.py) or that
installing the package put into it.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cosim  # noqa: E402 (the package beside this script)
from cosim.monitor import DEFAULT_ENDPOINT, Monitor, MonitorTimeout  # noqa: E402


def describe(sample):
    parts = [f"{sample.step}", f"of {sample.total_steps}", f"T={sample.T:.4f}",
             f"t={sample.t:.6g}s", f"{sample.steps_per_second:.0f} steps/s",
             f"eta={sample.eta_seconds:.1f}s"]
    if sample.mass_drift is not None:
        parts.append(f"mass_drift={sample.mass_drift:.2e} Ma={sample.peak_mach:.3f}")
        if sample.field is not None:
            parts.append(f"field={sample.field['nx']}x{sample.field['ny']}")
    if sample.grain_kinetic_energy is not None:
        count = len(sample.grains["x"]) if sample.grains else 0
        parts.append(f"grains={count} KE={sample.grain_kinetic_energy:.3g}J/m")
    parts += [f"{name}={value:.6g}" for name, value in sample.probes.items()]
    if sample.final:
        parts.append(f"END {sample.status}" + (f": {sample.reason}" if sample.reason else ""))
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
    try:
        monitor = Monitor(args.endpoint, timeout=args.timeout or None, count=args.count or None,
                          server_key=args.server_key, proto_dir=args.proto_dir)
    except ImportError as error:
        sys.exit(f"cosim_watch: {error}")
    last = None
    try:
        with monitor:
            for sample in monitor:
                print(describe(sample), flush=True)
                last = sample
    except MonitorTimeout as error:
        print(f"cosim_watch: {error}", file=sys.stderr)
        return 4
    except KeyboardInterrupt:
        return 0
    if last is not None and last.final:
        return 0 if last.status == "completed" else 3
    return 0


if __name__ == "__main__":
    assert cosim.__version__
    sys.exit(main())
