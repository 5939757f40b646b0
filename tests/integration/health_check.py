#!/usr/bin/env python3
"""A client in another language: Python grpcio asks a real pendulard for the
standard grpc.health.v1 health check and lists its services through server
reflection, with no generated code, the way a generic gRPC tool would.
Exits 0 when the answer is SERVING and reflection lists Pendular's services."""
import subprocess
import sys
import tempfile

import grpc

PENDULARD = sys.argv[1]

# HealthCheckRequest{service=""} encodes to no bytes; HealthCheckResponse{status=SERVING}
# is field 1, varint 1: b"\x08\x01".
SERVING = b"\x08\x01"
# ServerReflectionRequest{list_services=""}: field 7, length-delimited, empty.
LIST_SERVICES = b"\x3a\x00"


def main() -> int:
    with tempfile.TemporaryDirectory() as data_dir:
        proc = subprocess.Popen([PENDULARD, "--listen", "127.0.0.1:0", "--data-dir", data_dir],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = proc.stdout.readline()  # blocks until the daemon is ready, no guessing
            if not line.startswith("listening on "):
                print(f"pendulard did not start: {line!r}")
                return 1
            address = line.split()[-1]
            with grpc.insecure_channel(address) as channel:
                check = channel.unary_unary("/grpc.health.v1.Health/Check",
                                            request_serializer=lambda b: b,
                                            response_deserializer=lambda b: b)
                answer = check(b"", timeout=10)
                reflect = channel.stream_stream(
                    "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                    request_serializer=lambda b: b, response_deserializer=lambda b: b)
                listing = b"".join(reflect(iter([LIST_SERVICES]), timeout=10))
            if answer != SERVING:
                print(f"health answered {answer!r}, expected SERVING {SERVING!r}")
                return 1
            for service in (b"pendular.v1.ServerService", b"pendular.v1.BridgeService",
                            b"pendular.v1.TableService", b"pendular.v1.ExperimentService",
                            b"grpc.health.v1.Health"):
                if service not in listing:
                    print(f"reflection does not list {service!r}: {listing!r}")
                    return 1
            print("reflection: lists all services")
            print("health: SERVING")
            return 0
        finally:
            proc.terminate()
            proc.wait(timeout=10)


if __name__ == "__main__":
    sys.exit(main())
