#!/usr/bin/python3
"""pendular-run triaxial --sample-cache DIR as a user runs it: the first run of a sample prepares
and stores it, a run at another theta starts from it with the same CSV as a run without the cache,
and a damaged file is reported and replaced. Usage: sample_cache_cli.py PENDULAR_RUN"""
import os
import subprocess
import sys
import tempfile

RUN = sys.argv[1]
BASE = ["triaxial", "--particles", "200", "--seed", "3", "--confining", "20kPa", "--max-strain", "0.01",
        "--suction", "20kPa"]


def run(args):
    p = subprocess.run([RUN] + BASE + args, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stderr


def csv(d):
    with open(os.path.join(d, "triaxial.csv"), "rb") as f:
        return f.read()


with tempfile.TemporaryDirectory() as tmp:
    cache = os.path.join(tmp, "samples")
    err = run(["--theta", "20", "--sample-cache", cache, "--out", os.path.join(tmp, "a")])
    assert "prepared sample: fresh, stored " in err, err
    files = os.listdir(cache)
    assert len(files) == 1 and files[0].endswith(".sample"), files
    err = run(["--theta", "50", "--sample-cache", cache, "--out", os.path.join(tmp, "b")])
    assert "prepared sample: cached " + files[0][:-len(".sample")] in err, err
    run(["--theta", "50", "--out", os.path.join(tmp, "plain")])
    assert csv(os.path.join(tmp, "b")) == csv(os.path.join(tmp, "plain")), "cached run differs from a fresh one"
    path = os.path.join(cache, files[0])
    with open(path, "r+b") as f:
        f.seek(os.path.getsize(path) // 2)
        byte = f.read(1)
        f.seek(-1, 1)
        f.write(bytes([byte[0] ^ 0x20]))
    err = run(["--theta", "50", "--sample-cache", cache, "--out", os.path.join(tmp, "c")])
    assert "is unusable (damaged (checksum mismatch))" in err and "fresh, stored" in err, err
    assert csv(os.path.join(tmp, "c")) == csv(os.path.join(tmp, "plain"))
    p = subprocess.run([RUN] + BASE + ["--sample-cache", cache, "--vtk", os.path.join(tmp, "v")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, (p.returncode, p.stderr)  # a cached run would have no preparation records
print("ok")
