#!/usr/bin/env python3
"""A job's VTK records and its own packing, through a real pendulard and the `pendular` CLI:
`pendular submit triaxial --packing FILE --vtk-interval X` queues a triaxial that starts from the
uploaded packing; `pendular results ID --vtk DIR` fetches the records, which VTK's own readers
(Debian's python3-vtk9) read back with the packing's particle count and radii, and the job's
summary agrees. A damaged or missing file on the daemon's side is DATA_LOSS naming it and leaves
DIR empty; bad packings, a packing over --max-packing-mb and a bad vtk_interval are one line and
exit 2, naming the field.

usage: vtk_packing_daemon.py PENDULARD PENDULAR"""
import json
import os
import random
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import vtk  # Debian: python3-vtk9 (deploy/install-deps.sh)

pendulard, pendular = sys.argv[1:3]
failures = []
N_SIDE, SPACING_M = 5, 3.0e-4  # a loose 5 x 5 x 5 lattice of spheres, radii 0.09 .. 0.11 mm


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def cli(address, *args):
    return subprocess.run([pendular, "--server", address, *args], capture_output=True, text=True, timeout=120)


def write_packing(path, overlap=False, outside=False):
    rng = random.Random(7)
    cell = N_SIDE * SPACING_M
    radii = []
    with open(path, "w") as f:
        f.write(f"# cell {cell:.10e} {cell:.10e} {cell:.10e}\n")
        for i in range(N_SIDE):
            for j in range(N_SIDE):
                for k in range(N_SIDE):
                    r = rng.uniform(0.9e-4, 1.1e-4)
                    x, y, z = ((n + 0.5) * SPACING_M + rng.uniform(-2e-5, 2e-5) for n in (i, j, k))
                    if overlap and (i, j, k) == (0, 0, 1):
                        z = 0.5 * SPACING_M + 0.5e-4  # half a radius from particle (0, 0, 0): deep overlap
                    if outside and (i, j, k) == (4, 4, 4):
                        x = cell * 1.5
                    radii.append(r)
                    f.write(f"{x:.10e} {y:.10e} {z:.10e} {r:.10e}\n")
    return radii


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        raise RuntimeError(f"vtk could not read {path}")
    return r.GetOutput()


def one_line_exit2(p, words, what):
    text = p.stderr.strip()
    check(p.returncode == 2 and "\n" not in text and all(w in text for w in words),
          f"{what}: exit {p.returncode}, {p.stderr!r} (expected exit 2, one line with {words})")


def disk_full(work):
    """A data directory on a 4 MiB tmpfs that VTK records fill: the job fails saying the disk is full
    and naming the data directory, its partial files are removed, the daemon serves on."""
    data = os.path.join(work, "small")
    os.makedirs(data)
    m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", data], capture_output=True, text=True)
    if m.returncode != 0:
        print(f"SKIP disk full: cannot mount a tmpfs ({m.stderr.strip()}); needs root")
        return
    try:
        proc = subprocess.Popen([pendulard, "--listen", "127.0.0.1:0", "--data-dir", data, "--workers", "1",
                                 "--max-vtk-records", "100000"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                text=True)
        try:
            address = proc.stdout.readline().split()[-1]
            p = cli(address, "submit", "isotropic", "--particles", "300", "--vtk-interval", "1")
            check(p.returncode == 0, f"disk full submit: {p.stderr}")
            job = p.stdout[p.stdout.find("j-"):][:14]
            status = {}
            for _ in range(3000):
                status = json.loads(cli(address, "-o", "json", "status", job).stdout)
                if status["state"] in ("succeeded", "failed", "cancelled"):
                    break
                time.sleep(0.2)
            check(status["state"] == "failed" and status["error"].startswith("disk full: " + data)
                  and "VTK records" in status["error"], f"disk full: {status}")
            check(not os.path.exists(os.path.join(data, "vtk", job)), "a job that filled the disk kept its files")
            check(cli(address, "info").returncode == 0 and proc.poll() is None, "the daemon did not serve on")
            print(f"disk full: {status['error'][:160]}")
        finally:
            proc.terminate()
            proc.wait(30)
    finally:
        subprocess.run(["umount", data], capture_output=True)


def main():
    with tempfile.TemporaryDirectory() as work:
        data = os.path.join(work, "data")
        proc = subprocess.Popen([pendulard, "--listen", "127.0.0.1:0", "--data-dir", data, "--workers", "2",
                                 "--max-packing-mb", "0.05", "--max-vtk-records", "6"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                text=True)
        try:
            line = proc.stdout.readline()
            if not line.startswith("listening on "):
                print(f"pendulard did not start: {line!r}")
                return 1
            address = line.split()[-1]
            packing = os.path.join(work, "lattice.xyzr")
            radii = write_packing(packing)
            sub = cli(address, "submit", "triaxial", "--packing", packing, "--vtk-interval", "0.005",
                      "--max-strain", "0.01", "--confining", "20kPa")
            check(sub.returncode == 0, f"submit: exit {sub.returncode}: {sub.stderr}")
            job = sub.stdout[sub.stdout.find("j-"):][:14]
            plain = cli(address, "submit", "triaxial", "--particles", "120", "--max-strain", "0.005").stdout
            plain = plain[plain.find("j-"):][:14]
            state = ""
            for _ in range(1500):
                state = json.loads(cli(address, "-o", "json", "status", job).stdout)["state"]
                if state in ("succeeded", "failed", "cancelled"):
                    break
                time.sleep(0.2)
            check(state == "succeeded", f"job {job} {state}: {cli(address, '-o', 'json', 'status', job).stdout}")
            if failures:
                return 1
            spec = json.loads(cli(address, "-o", "json", "status", job).stdout)
            got = cli(address, "-o", "json", "results", job)
            summary = json.loads(got.stdout)["summary"]
            check(summary["particles"] == N_SIDE ** 3, f"summary particles {summary['particles']}")

            out = os.path.join(work, "fetched")
            f = cli(address, "-o", "json", "results", job, "--vtk", out)
            check(f.returncode == 0, f"results --vtk: exit {f.returncode}: {f.stderr}")
            fetched = json.loads(f.stdout)
            kept = sorted(n for n in os.listdir(os.path.join(data, "vtk", job)) if n != "manifest.pb")
            check(sorted(os.listdir(out)) == kept, f"fetched {sorted(os.listdir(out))}, the daemon keeps {kept}")
            check(fetched["files"] == len(kept), f"results --vtk says {fetched['files']} files, {len(kept)} kept")
            for n in kept:
                with open(os.path.join(out, n), "rb") as a, open(os.path.join(data, "vtk", job, n), "rb") as b:
                    check(a.read() == b.read(), f"{n} differs from the daemon's copy")
            # The prepared sample and loading records at axial strain 0, 0.005 and 0.01.
            entries = [e.attrib for e in ET.parse(os.path.join(out, "particles.pvd")).getroot().iter("DataSet")]
            check([e["phase"] for e in entries] == ["prepared"] + ["loading"] * 3, f"records {entries}")
            for e in entries:
                g = read(os.path.join(out, e["file"]))
                check(g.GetNumberOfPoints() == N_SIDE ** 3, f"{e['file']}: {g.GetNumberOfPoints()} particles")
                a = g.GetPointData().GetArray("radius")
                got_r = sorted(a.GetTuple1(i) for i in range(a.GetNumberOfTuples()))
                check(all(abs(x - y) <= 1e-6 * y for x, y in zip(got_r, sorted(radii))),
                      f"{e['file']}: radii are not the packing's")
            print(f"job {job}: {len(kept)} files, {fetched['bytes']} bytes; {len(entries)} records of "
                  f"{N_SIDE ** 3} particles from the uploaded packing")
            check("content" not in json.dumps(spec.get("spec", {}).get("scene", {}).get("packing", {})),
                  "GetJob hands the packing's content back")

            # A job without VTK records: said so, exit 1.
            for _ in range(600):
                if json.loads(cli(address, "-o", "json", "status", plain).stdout)["state"] == "succeeded":
                    break
                time.sleep(0.2)
            p = cli(address, "results", plain, "--vtk", os.path.join(work, "none"))
            check(p.returncode == 1 and "vtk_interval" in p.stderr, f"no VTK: {p.returncode} {p.stderr!r}")

            # Damage on the daemon's side: DATA_LOSS naming the file; nothing lands in DIR.
            victim = os.path.join(data, "vtk", job, "particles_0002.vtu")
            with open(victim, "r+b") as v:
                v.seek(100)
                b = v.read(1)
                v.seek(100)
                v.write(bytes([b[0] ^ 0x20]))
            bad = os.path.join(work, "damaged")
            p = cli(address, "results", job, "--vtk", bad)
            check(p.returncode == 1 and "particles_0002.vtu" in p.stderr and "damaged" in p.stderr,
                  f"damaged file: exit {p.returncode}, {p.stderr!r}")
            check(not os.path.exists(bad), f"a failed fetch left {bad}")
            os.remove(os.path.join(data, "vtk", job, "menisci_0001.vtu"))
            p = cli(address, "results", job, "--vtk", bad)
            check(p.returncode == 1 and "menisci_0001.vtu" in p.stderr and "missing" in p.stderr,
                  f"missing file: exit {p.returncode}, {p.stderr!r}")
            os.remove(os.path.join(data, "vtk", job, "manifest.pb"))
            p = cli(address, "results", job, "--vtk", bad)
            check(p.returncode == 1 and "manifest" in p.stderr, f"missing manifest: {p.returncode} {p.stderr!r}")

            # The daemon's bound on records: a triaxial asking for more is refused at submit; an
            # isotropic (whose count depends on its servo) fails when it reaches it, keeping nothing.
            p = cli(address, "submit", "triaxial", "--vtk-interval", "0.001", "--max-strain", "0.01")
            one_line_exit2(p, ["outputs.vtk_interval", "limit of 6", "--max-vtk-records"], "13 records asked")
            p = cli(address, "submit", "isotropic", "--particles", "120", "--vtk-interval", "1")
            check(p.returncode == 0, f"isotropic submit: {p.stderr}")
            iso = p.stdout[p.stdout.find("j-"):][:14]
            status = {}
            for _ in range(1500):
                status = json.loads(cli(address, "-o", "json", "status", iso).stdout)
                if status["state"] in ("succeeded", "failed", "cancelled"):
                    break
                time.sleep(0.2)
            check(status["state"] == "failed" and "limit of 6 records" in status["error"]
                  and "--max-vtk-records" in status["error"], f"isotropic past the bound: {status}")
            check(not os.path.exists(os.path.join(data, "vtk", iso)), "a failed job kept its VTK files")

            # Bad packings and a bad interval: one line, exit 2, naming the field and what is wrong.
            for kw, words in (({"overlap": True}, ["scene.packing", "overlap"]),
                              ({"outside": True}, ["scene.packing", "cell"])):
                path = os.path.join(work, "bad.xyzr")
                write_packing(path, **kw)
                one_line_exit2(cli(address, "submit", "triaxial", "--packing", path), words, f"packing {kw}")
            with open(os.path.join(work, "few.xyzr"), "w") as g:
                g.write("".join(open(packing).readlines()[:11]))  # the header and 10 spheres
            one_line_exit2(cli(address, "submit", "triaxial", "--packing", os.path.join(work, "few.xyzr")),
                           ["scene.packing", "[50, 2000000] particles", "got 10 particles"], "10 spheres")
            with open(os.path.join(work, "garbage.xyzr"), "w") as g:
                g.write("# cell 1e-3 1e-3 1e-3\n1e-4 2e-4 x 1e-4\n")
            one_line_exit2(cli(address, "submit", "isotropic", "--packing", os.path.join(work, "garbage.xyzr")),
                           ["scene.packing", "garbage.xyzr:2"], "unparsable packing")
            with open(os.path.join(work, "big.xyzr"), "w") as g:
                g.write(open(packing).read() * 8)  # about 60 kB, over --max-packing-mb 0.05
            one_line_exit2(cli(address, "submit", "triaxial", "--packing", os.path.join(work, "big.xyzr")),
                           ["scene.packing.content", "--max-packing-mb", "0.05 MiB"], "packing over the limit")
            one_line_exit2(cli(address, "submit", "triaxial", "--packing", packing, "--vtk-interval", "0.7"),
                           ["outputs.vtk_interval", "0.5"], "vtk_interval 0.7")
            one_line_exit2(cli(address, "submit", "isotropic", "--vtk-interval", "2.5"),
                           ["outputs.vtk_interval", "whole number"], "vtk_interval 2.5 steps")
        finally:
            proc.terminate()
            proc.wait(30)
        disk_full(work)
    print(f"{len(failures)} failed" if failures else "vtk and packing through the daemon: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
