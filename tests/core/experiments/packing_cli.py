#!/usr/bin/env python3
"""pendular-run --packing as a user runs it: a peer-bench xyzr packing and its LAMMPS twin run a
triaxial test, a saved sample runs --as-prepared, and bad packings are one line and exit 2.

usage: packing_cli.py PENDULAR_RUN SHARED_DIR"""
import json
import os
import subprocess
import sys
import tempfile

run, shared = sys.argv[1:3]
packings = os.path.join(shared, "peer-bench", "packings")
if not os.path.isdir(packings):
    # The peer-bench packings live beside the checkout, not in it; a machine without them skips
    # (ctest SKIP_RETURN_CODE 77) rather than fails or passes.
    print(f"skipped: no peer-bench packings at {packings}")
    sys.exit(77)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def pr(*args, timeout=900):
    return subprocess.run([run, *args], capture_output=True, text=True, timeout=timeout)


def bad(args, words):
    p = pr(*args, timeout=120)
    one_line = p.stderr.count("\n") == 1 and p.stderr.startswith("error: ")
    check(p.returncode == 2 and one_line and all(w in p.stderr for w in words),
          f"{' '.join(args)}: exit {p.returncode}, stderr {p.stderr!r}")


def main():
    if not os.path.isdir(packings):
        print(f"the peer-bench packings are not at {packings}")
        return 1
    with tempfile.TemporaryDirectory() as work:
        for name, n in (("dense_5000.xyzr", 5000), ("pack_1000.data", 1000)):
            p = pr("triaxial", "--packing", os.path.join(packings, name), "--confining", "20kPa", "--max-strain", "0.002")
            check(p.returncode == 0, f"{name}: exit {p.returncode}: {p.stderr[-300:]}")
            if p.returncode == 0:
                s = json.loads(p.stdout)["summary"]  # the layout of `pendular results -o json`
                check(s["particles"] == n and s["completed"] and s["converged"], f"{name}: {p.stdout[:300]}")
                print(f"{name}: {n} particles, porosity at loading {s['porosity_initial']}, peak q {s['peak_q_pa']} Pa")

        # A sample saved at 20 kPa, loaded as prepared: no compaction.
        saved = os.path.join(work, "s.xyzr")
        p = pr("isotropic", "--particles", "300", "--pressure", "20kPa", "--save", saved)
        check(p.returncode == 0, f"isotropic --save: {p.stderr[-300:]}")
        p = pr("triaxial", "--packing", saved, "--as-prepared", "--confining", "20kPa", "--max-strain", "0.002")
        check(p.returncode == 0, f"--as-prepared: exit {p.returncode}: {p.stderr[-300:]}")
        if p.returncode == 0:
            s = json.loads(p.stdout)["summary"]
            check(s["preparation_steps"] == 1, f"--as-prepared compacted: {s['preparation_steps']} preparation steps")
        # The same sample is not at 40 kPa; a peer packing (made with a softer law) is not at 20 kPa.
        bad(["triaxial", "--packing", saved, "--as-prepared", "--confining", "40kPa"], ["--as-prepared", "40000 Pa"])
        bad(["swcc", "--packing", os.path.join(packings, "dense_1000.xyzr"), "--as-prepared", "--pressure", "10kPa",
             "--suctions", "10kPa", "--menisci", "contacts_only"], ["--as-prepared"])

        # Broken files.
        dup = os.path.join(work, "dup.xyzr")
        with open(saved) as f:
            lines = f.read().splitlines()
        with open(dup, "w") as f:
            f.write("\n".join(lines + [lines[5]]) + "\n")  # line 6 again as the last line
        bad(["triaxial", "--packing", dup], ["--packing", "line 6 and line 302 overlap"])
        outside = os.path.join(work, "outside.xyzr")
        with open(outside, "w") as f:
            f.write("\n".join(lines[:3] + ["1 1 1 2e-5"] + lines[3:]) + "\n")
        bad(["isotropic", "--packing", outside], ["--packing", "line 4: centre", "outside the cell"])
        data = os.path.join(work, "bad.data")
        with open(data, "w") as f:
            f.write("title\n2 atoms\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n0 1e-3 zlo zhi\n\nAtoms # sphere\n\n1 1 3e-5 2650 1e-4\n")
        bad(["triaxial", "--packing", data], ["--packing", "bad.data:9:", "atom_style sphere"])
        bad(["triaxial", "--packing", os.path.join(work, "missing.xyzr")], ["--packing"])
        bad(["triaxial", "--packing", saved, "--particles", "400"], ["--packing", "--particles"])
        bad(["triaxial", "--as-prepared"], ["--as-prepared"])
    print(f"{len(failures)} failed" if failures else "packing cli: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
