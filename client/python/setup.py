"""Generates the gRPC modules from ../../proto at build time (pendular/v1/*_pb2.py and
*_pb2_grpc.py inside the package): with protoc and grpc_python_plugin (Debian's
protobuf-compiler and protobuf-compiler-grpc, the versions of Debian's python3-protobuf and
python3-grpcio), else with grpc_tools. PENDULAR_PROTO_DIR overrides where the .proto files are."""
import os
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
PROTOS = ["bridge", "experiments", "files", "server", "store", "tables"]


def proto_dir():
    d = os.environ.get("PENDULAR_PROTO_DIR") or os.path.join(HERE, "..", "..", "proto")
    if not os.path.isfile(os.path.join(d, "pendular", "v1", "experiments.proto")):
        sys.exit(f"pendular: no proto/ at {d} (set PENDULAR_PROTO_DIR to the checkout's proto/ folder)")
    return os.path.abspath(d)


def generate(out):
    src = proto_dir()
    files = [os.path.join("pendular", "v1", f"{p}.proto") for p in PROTOS]
    protoc, plugin = shutil.which("protoc"), shutil.which("grpc_python_plugin")
    if protoc and plugin:
        cmd = [protoc, f"--proto_path={src}", f"--python_out={out}", f"--grpc_python_out={out}",
               f"--plugin=protoc-gen-grpc_python={plugin}", *files]
    else:
        cmd = [sys.executable, "-m", "grpc_tools.protoc", f"--proto_path={src}", f"--python_out={out}",
               f"--grpc_python_out={out}", *files]
    subprocess.run(cmd, check=True)
    open(os.path.join(out, "pendular", "v1", "__init__.py"), "w").close()


class BuildWithProtos(build_py):
    def run(self):
        super().run()
        generate(self.build_lib)


setup(cmdclass={"build_py": BuildWithProtos})
