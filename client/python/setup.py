"""Builds the cosim package; on the way, the monitor's wire module.

cosim.Monitor decodes frames with the classes protoc generates from the
repository's proto/cosim.proto. When that file and protoc are at hand (as in
the repository, with Debian's protobuf-compiler), the generated module is put
into the package (cosim/_wire/cosim_pb2.py), so that an installed package
needs no build folder. Without them the package still installs; the monitor
then looks for a build folder (cosim/monitor.py says where).
"""
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO = os.path.join(HERE, "..", "..", "proto", "cosim.proto")


class BuildWithWireModule(build_py):
    def run(self):
        super().run()
        protoc = shutil.which("protoc")
        if protoc is None or not os.path.isfile(PROTO):
            print("cosim: protoc or proto/cosim.proto not found: the wire module is not "
                  "packaged (cosim.Monitor will look in a build folder)")
            return
        target = os.path.join(self.build_lib, "cosim", "_wire")
        os.makedirs(target, exist_ok=True)
        subprocess.check_call([protoc, "--python_out=" + target,
                               "-I", os.path.dirname(os.path.abspath(PROTO)),
                               os.path.abspath(PROTO)])


setup(cmdclass={"build_py": BuildWithWireModule})
