#!/usr/bin/python3
"""What going through Slurm costs a job, against the daemon's own workers, on this machine.

Starts the local Slurm (deploy/slurm-local.sh start) and two daemons side by side, one with
--executor local --workers W and one with --executor slurm (W = the Slurm node's CPUs), and runs
the same work on each:

  1. `--single N` jobs one after the other: each job's span in the store (started_at, when it was
     claimed, to finished_at, when its result was stored) against its own compute time (the
     result's wall_s). The difference is the per-job overhead: sbatch, Slurm's scheduling, the
     runner's start on the node, the result file and the daemon's poll.
  2. a campaign of `--campaign N` jobs at once: wall time from submit to the last result.

Prints one table; the ratios are from this one run (the machine is shared and noisy).

usage: bench/cluster/slurm_overhead.py [--build build] [--single 5] [--campaign 8] [--particles 300]
                                       [--strain 0.03]"""
import argparse
import datetime
import importlib
import os
import statistics
import subprocess
import sys
import tempfile
import time

import grpc

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def unary(channel, method, response_cls):
    return channel.unary_unary(method, request_serializer=lambda m: m.SerializeToString(),
                               response_deserializer=response_cls.FromString)


def stamp(s):
    return datetime.datetime.strptime(s, "%Y-%m-%dT%H:%M:%S.%fZ").timestamp()


class Daemon:
    def __init__(self, build, data_dir, args, pb):
        self.proc = subprocess.Popen([os.path.join(build, "bin", "pendulard"), "--listen", "127.0.0.1:0",
                                      "--data-dir", data_dir, *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline()
        if not line.startswith("listening on "):
            raise SystemExit(f"pendulard did not start: {line!r}")
        self.channel = grpc.insecure_channel(line.split()[-1])
        self.pb = pb
        self.get = unary(self.channel, "/pendular.v1.ExperimentService/GetJob", pb.Job)
        self.submit_one = unary(self.channel, "/pendular.v1.ExperimentService/SubmitExperiment",
                                pb.SubmitExperimentResponse)
        self.submit_many = unary(self.channel, "/pendular.v1.ExperimentService/SubmitCampaign",
                                 pb.SubmitCampaignResponse)
        self.results = unary(self.channel, "/pendular.v1.ExperimentService/GetResults", pb.GetResultsResponse)

    def wait(self, ids, timeout=900):
        end = time.time() + timeout
        while time.time() < end:
            jobs = [self.get(self.pb.GetJobRequest(id=i), timeout=30) for i in ids]
            if all(j.state in ("succeeded", "failed", "cancelled") for j in jobs):
                bad = [j for j in jobs if j.state != "succeeded"]
                if bad:
                    raise SystemExit(f"job {bad[0].id} {bad[0].state}: {bad[0].error}")
                return jobs
            time.sleep(0.05)
        raise SystemExit("jobs did not finish in time")

    def stop(self):
        self.proc.terminate()
        self.proc.wait(30)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(root, "build"))
    ap.add_argument("--single", type=int, default=5)
    ap.add_argument("--campaign", type=int, default=8)
    ap.add_argument("--particles", type=int, default=300)
    ap.add_argument("--strain", type=float, default=0.03)
    a = ap.parse_args()

    out = subprocess.run([os.path.join(root, "deploy", "slurm-local.sh"), "start"], capture_output=True, text=True)
    conf = [l for l in out.stdout.splitlines() if l.startswith("SLURM_CONF=")]
    if out.returncode != 0 or not conf:
        raise SystemExit("deploy/slurm-local.sh start failed: " + out.stderr.strip())
    os.environ["SLURM_CONF"] = conf[-1].split("=", 1)[1]
    cpus = int(subprocess.run(["sinfo", "-h", "-o", "%c"], capture_output=True, text=True).stdout.split()[0])

    with tempfile.TemporaryDirectory() as work:
        gen = os.path.join(work, "gen")
        os.makedirs(gen)
        protoc = os.path.join("/usr/bin", "protoc")
        subprocess.run([protoc, f"--proto_path={root}/proto", f"--python_out={gen}",
                        "pendular/v1/experiments.proto"], check=True)
        sys.path.insert(0, gen)
        pb = importlib.import_module("pendular.v1.experiments_pb2")

        def spec(seed):
            s = pb.ExperimentSpec()
            s.scene.particles = a.particles
            s.scene.seed = seed
            s.triaxial.max_axial_strain = a.strain
            return s

        rows = []
        for name, args in (("local", ["--executor", "local", "--workers", str(cpus)]),
                           ("slurm", ["--executor", "slurm", "--slurm-poll-ms", "250"])):
            d = Daemon(a.build, os.path.join(work, name), args, pb)
            try:
                spans, computes = [], []
                for i in range(a.single):
                    jid = d.submit_one(pb.SubmitExperimentRequest(spec=spec(i + 1)), timeout=30).id
                    j = d.wait([jid])[0]
                    r = d.results(pb.GetResultsRequest(id=jid, page_size=1), timeout=30)
                    spans.append(stamp(j.finished_at) - stamp(j.started_at))
                    computes.append(r.summary.wall_s)
                c = pb.CampaignSpec(base=spec(1), seeds=list(range(1, a.campaign + 1)))
                t0 = time.time()
                resp = d.submit_many(pb.SubmitCampaignRequest(campaign=c), timeout=30)
                d.wait(list(resp.job_ids))
                campaign_wall = time.time() - t0
            finally:
                d.stop()
            over = [s - c for s, c in zip(spans, computes)]
            rows.append((name, statistics.mean(computes), statistics.mean(spans), statistics.mean(over),
                         max(over), campaign_wall))

    print(f"# {a.single} single jobs and a campaign of {a.campaign}, triaxial {a.particles} particles to "
          f"strain {a.strain}; local --workers {cpus}, Slurm node of {cpus} CPUs, 1 CPU per job")
    print(f"{'executor':9} {'compute_s':>10} {'span_s':>8} {'overhead_s':>11} {'max_over_s':>11} "
          f"{'campaign_wall_s':>16}")
    for n, comp, span, ov, mx, cw in rows:
        print(f"{n:9} {comp:10.3f} {span:8.3f} {ov:11.3f} {mx:11.3f} {cw:16.2f}")
    (_, _, _, ov_l, _, cw_l), (_, _, _, ov_s, _, cw_s) = rows
    print(f"Slurm adds {ov_s - ov_l:.2f} s per job; campaign wall ratio slurm/local {cw_s / cw_l:.2f}")


if __name__ == "__main__":
    main()
