#!/usr/bin/env python3
"""A client in another language: Python grpcio speaks to a real pendulard
through the same .proto files. Message classes come from protoc --python_out
at test time; calls go through grpcio's generic stubs, so no gRPC plugin for
Python is needed.

usage: python_client.py PENDULARD PROTOC PROTO_DIR"""
import importlib
import os
import subprocess
import sys
import tempfile

import grpc

pendulard, protoc, proto_dir = sys.argv[1:4]


def unary(channel, method, response_cls):
    return channel.unary_unary(method, request_serializer=lambda m: m.SerializeToString(),
                               response_deserializer=response_cls.FromString)


def main() -> int:
    with tempfile.TemporaryDirectory() as work:
        gen = os.path.join(work, "gen")
        os.makedirs(gen)
        protos = ["pendular/v1/server.proto", "pendular/v1/experiments.proto"]
        subprocess.run([protoc, f"--proto_path={proto_dir}", f"--python_out={gen}", *protos], check=True)
        sys.path.insert(0, gen)
        server_pb2 = importlib.import_module("pendular.v1.server_pb2")
        exp_pb2 = importlib.import_module("pendular.v1.experiments_pb2")

        data_dir = os.path.join(work, "data")
        proc = subprocess.Popen([pendulard, "--listen", "127.0.0.1:0", "--data-dir", data_dir],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = proc.stdout.readline()  # the daemon's readiness line
            if not line.startswith("listening on "):
                print(f"pendulard did not start: {line!r}")
                return 1
            address = line.split()[-1]
            with grpc.insecure_channel(address) as ch:
                info = unary(ch, "/pendular.v1.ServerService/ServerInfo", server_pb2.ServerInfoResponse)(
                    server_pb2.ServerInfoRequest(), timeout=10)
                print(f"server {info.version} pid {info.pid}")

                spec = exp_pb2.ExperimentSpec()
                spec.scene.particles = 120
                spec.triaxial.confining_pa = 20e3
                spec.triaxial.max_axial_strain = 0.01
                submit = unary(ch, "/pendular.v1.ExperimentService/SubmitExperiment", exp_pb2.SubmitExperimentResponse)
                job = submit(exp_pb2.SubmitExperimentRequest(spec=spec, idempotency_key="py-1"), timeout=30)
                again = submit(exp_pb2.SubmitExperimentRequest(spec=spec, idempotency_key="py-1"), timeout=30)
                if again.id != job.id:
                    print(f"idempotency broken: {job.id} then {again.id}")
                    return 1

                watch = ch.unary_stream("/pendular.v1.ExperimentService/WatchJob",
                                        request_serializer=lambda m: m.SerializeToString(),
                                        response_deserializer=exp_pb2.JobProgress.FromString)
                state = ""
                for p in watch(exp_pb2.WatchJobRequest(id=job.id), timeout=300):
                    state = p.state
                if state != "succeeded":
                    print(f"job {job.id} ended {state}")
                    return 1

                res = unary(ch, "/pendular.v1.ExperimentService/GetResults", exp_pb2.GetResultsResponse)(
                    exp_pb2.GetResultsRequest(id=job.id), timeout=30)
                if res.summary.particles != 120 or len(res.series) < 2:
                    print(f"unexpected results: {res.summary.particles} particles, {len(res.series)} rows")
                    return 1

                bad = exp_pb2.ExperimentSpec()
                bad.scene.particles = 5
                bad.triaxial.confining_pa = 20e3
                try:
                    submit(exp_pb2.SubmitExperimentRequest(spec=bad), timeout=30)
                    print("a 5-particle spec was accepted")
                    return 1
                except grpc.RpcError as e:
                    if e.code() != grpc.StatusCode.INVALID_ARGUMENT or "scene.particles" not in e.details():
                        print(f"bad spec answered {e.code()}: {e.details()}")
                        return 1
            print(f"job {job.id}: {len(res.series)} rows, peak q {res.summary.peak_q_pa:.1f} Pa")
            return 0
        finally:
            proc.terminate()
            proc.wait(timeout=10)


if __name__ == "__main__":
    sys.exit(main())
