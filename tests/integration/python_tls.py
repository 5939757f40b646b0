#!/usr/bin/env python3
"""The Python client against a TLS pendulard with tokens, through pendular_secure.secure_channel:
the right token is served, no token or a wrong one is UNAUTHENTICATED, another user's job is
PERMISSION_DENIED.

usage: python_tls.py PENDULARD PROTOC PROTO_DIR"""
import importlib
import os
import subprocess
import sys
import tempfile

import grpc

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pendular_secure import secure_channel  # noqa: E402

pendulard, protoc, proto_dir = sys.argv[1:4]
ALICE, BOB = "alice-python-token-0123456789", "bob-python-token-0123456789"


def unary(channel, method, response_cls):
    return channel.unary_unary(method, request_serializer=lambda m: m.SerializeToString(),
                               response_deserializer=response_cls.FromString)


def code_of(call):
    try:
        call()
    except grpc.RpcError as e:
        return e.code()
    return grpc.StatusCode.OK


def main() -> int:
    with tempfile.TemporaryDirectory() as work:
        gen = os.path.join(work, "gen")
        os.makedirs(gen)
        subprocess.run([protoc, f"--proto_path={proto_dir}", f"--python_out={gen}", "pendular/v1/server.proto",
                        "pendular/v1/experiments.proto"], check=True)
        sys.path.insert(0, gen)
        server_pb2 = importlib.import_module("pendular.v1.server_pb2")
        exp_pb2 = importlib.import_module("pendular.v1.experiments_pb2")
        ssl = ("set -e; openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=ca -keyout ca.key -out ca.pem; "
               "openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout s.key -out s.csr; "
               "printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\\n' > san; "
               "openssl x509 -req -in s.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 1 -extfile san -out s.pem")
        subprocess.run(["sh", "-c", ssl], cwd=work, check=True, capture_output=True)
        tokens = os.path.join(work, "tokens")
        with open(tokens, "w") as f:
            f.write(f"{ALICE} alice user\n{BOB} bob user\n")
        os.chmod(tokens, 0o600)
        proc = subprocess.Popen([pendulard, "--listen", "127.0.0.1:0", "--data-dir", os.path.join(work, "data"),
                                 "--tls-cert", os.path.join(work, "s.pem"), "--tls-key", os.path.join(work, "s.key"),
                                 "--tokens", tokens, "--workers", "1"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = proc.stdout.readline()
            if not line.startswith("listening on "):
                print(f"pendulard did not start: {line!r}")
                return 1
            address = line.split()[-1]
            ca = os.path.join(work, "ca.pem")
            info = lambda ch: unary(ch, "/pendular.v1.ServerService/ServerInfo", server_pb2.ServerInfoResponse)(
                server_pb2.ServerInfoRequest(), timeout=10)
            failures = 0
            with secure_channel(address, tls_ca=ca, token=ALICE) as ch:
                print(f"server {info(ch).version} over TLS")
                spec = exp_pb2.ExperimentSpec()
                spec.scene.particles = 2000
                spec.triaxial.max_axial_strain = 0.2
                job = unary(ch, "/pendular.v1.ExperimentService/SubmitExperiment", exp_pb2.SubmitExperimentResponse)(
                    exp_pb2.SubmitExperimentRequest(spec=spec), timeout=10).id
                got = unary(ch, "/pendular.v1.ExperimentService/GetJob", exp_pb2.Job)(
                    exp_pb2.GetJobRequest(id=job), timeout=10)
                if got.owner != "alice":
                    print(f"owner {got.owner!r}, expected alice")
                    failures += 1
            os.environ["PENDULAR_TLS_CA"] = ca
            os.environ["PENDULAR_TOKEN"] = BOB
            with secure_channel(address) as ch:  # from the environment, like the CLI
                c = code_of(lambda: unary(ch, "/pendular.v1.ExperimentService/GetJob", exp_pb2.Job)(
                    exp_pb2.GetJobRequest(id=job), timeout=10))
                if c != grpc.StatusCode.PERMISSION_DENIED:
                    print(f"bob reading alice's job: {c}, expected PERMISSION_DENIED")
                    failures += 1
            del os.environ["PENDULAR_TOKEN"]
            for token, what in ((None, "no token"), ("wrong-token-0123456789abcdef", "a wrong token")):
                with secure_channel(address, tls_ca=ca, token=token) as ch:
                    c = code_of(lambda: info(ch))
                    if c != grpc.StatusCode.UNAUTHENTICATED:
                        print(f"{what}: {c}, expected UNAUTHENTICATED")
                        failures += 1
            try:
                del os.environ["PENDULAR_TLS_CA"]
                secure_channel(address, token=ALICE)
                print("a token without a CA was accepted")
                failures += 1
            except ValueError:
                pass
            print("ok" if failures == 0 else f"{failures} failure(s)")
            return 1 if failures else 0
        finally:
            proc.terminate()
            proc.wait(30)


if __name__ == "__main__":
    sys.exit(main())
