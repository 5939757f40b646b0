#!/usr/bin/env python3
"""pendular-run --vtk, read back with VTK's own Python readers (Debian's python3-vtk9): a wet
triaxial's series has the right files, counts, fields and ranges, and its loading frames agree with
the run's own records (triaxial.csv): menisci count, and sum of liquid volumes = Sr x void volume.

usage: vtk_readback.py PENDULAR_RUN"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk  # Debian: python3-vtk9 (deploy/install-deps.sh)

run = sys.argv[1]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        raise RuntimeError(f"vtk could not read {path}")
    return r.GetOutput()


def values(a):
    n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
    return [a.GetTuple(i) if c > 1 else a.GetTuple1(i) for i in range(n)]


def names(data):
    return sorted(data.GetArrayName(i) for i in range(data.GetNumberOfArrays()))


def field(g, name):
    return values(g.GetFieldData().GetArray(name))


PARTICLE_FIELDS = sorted(["id", "radius", "diameter", "velocity", "velocity_fluctuation", "angular_velocity", "force",
                          "coordination", "menisci"])
CONTACT_FIELDS = sorted(["ids", "overlap", "normal_force", "tangential_force", "tangential_force_magnitude", "force"])
MENISCUS_FIELDS = sorted(["ids", "capillary_force", "liquid_volume", "delta1_deg", "delta2_deg", "gap", "stretched",
                          "surface", "pi_rr", "pi_zz"])


def series(d, kind):
    root = ET.parse(os.path.join(d, kind + ".pvd")).getroot()
    return [e.attrib for e in root.iter("DataSet")]


def main():
    with tempfile.TemporaryDirectory() as work:
        vdir, out = os.path.join(work, "vtk"), os.path.join(work, "out")
        p = subprocess.run([run, "triaxial", "--particles", "300", "--confining", "20kPa", "--max-strain", "0.02",
                            "--suction", "20kPa", "--theta", "20", "--seed", "1", "--vtk", vdir, "--vtk-every", "0.005",
                            "--out", out], capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"triaxial exit {p.returncode}: {p.stderr[-400:]}")
        summary = json.loads(p.stdout)
        # The prepared sample plus loading records at 0, 0.005, 0.01, 0.015, 0.02.
        check(summary["vtk_records"] == 6, f"vtk_records {summary['vtk_records']}")
        rows = list(csv.DictReader(open(os.path.join(out, "triaxial.csv"))))
        strains_csv = [(float(r["axial_strain"]), r) for r in rows]

        entries = {k: series(vdir, k) for k in ("particles", "contacts", "menisci", "cell")}
        for k, e in entries.items():
            check(len(e) == 6, f"{k}.pvd lists {len(e)} records")
            check([x["file"] for x in e] == [f"{k}_{i:04d}.vtu" for i in range(6)], f"{k}.pvd files {e}")
            t = [float(x["timestep"]) for x in e]
            check(all(b > a for a, b in zip(t, t[1:])), f"{k}.pvd times not increasing: {t}")
        phases = [x["phase"] for x in entries["particles"]]
        check(phases == ["prepared"] + ["loading"] * 5, f"phases {phases}")
        strains = [float(x["strain"]) for x in entries["particles"][1:]]
        check(abs(strains[0]) < 1e-3 and strains[-1] >= 0.02, f"loading strains {strains}")

        compared = 0
        for i, e in enumerate(entries["particles"]):
            g = read(os.path.join(vdir, e["file"]))
            check(g.GetNumberOfPoints() == 300 and g.GetNumberOfCells() == 300, f"record {i}: {g.GetNumberOfPoints()} points")
            check(names(g.GetPointData()) == PARTICLE_FIELDS, f"record {i} particle fields {names(g.GetPointData())}")
            radius = values(g.GetPointData().GetArray("radius"))
            check(min(radius) > 0 and max(radius) / min(radius) <= 3 * (1 + 1e-9), "radii outside Table 1's grading")
            h = field(g, "cell_matrix_m")[0]
            lx, ly, lz = h[0], h[4], h[8]
            pts = [g.GetPoint(k) for k in range(g.GetNumberOfPoints())]
            check(all(0 <= x < lx and 0 <= y < ly and 0 <= z < lz for x, y, z in pts), f"record {i}: a centre outside the cell")
            check(abs(field(g, "strain")[0] - float(e["strain"])) <= 1e-9, f"record {i}: field strain vs pvd")

            c = read(os.path.join(vdir, entries["contacts"][i]["file"]))
            check(names(c.GetCellData()) == CONTACT_FIELDS, f"record {i} contact fields {names(c.GetCellData())}")
            check(c.GetNumberOfPoints() == 2 * c.GetNumberOfCells(), f"record {i}: contact lines")
            coord = values(g.GetPointData().GetArray("coordination"))
            check(sum(coord) == 2 * c.GetNumberOfCells(), f"record {i}: coordination sum {sum(coord)} vs contacts")
            fn = values(c.GetCellData().GetArray("normal_force"))
            check(all(f > 0 for f in fn), f"record {i}: a contact without repulsion")
            # Nearest image: every contact line shorter than the two largest diameters.
            for k in range(c.GetNumberOfCells()):
                a, b = c.GetPoint(2 * k), c.GetPoint(2 * k + 1)
                check(math.dist(a, b) < 2 * max(radius), f"record {i}: contact {k} drawn across the cell")
                if failures:
                    break

            m = read(os.path.join(vdir, entries["menisci"][i]["file"]))
            check(names(m.GetCellData()) == MENISCUS_FIELDS, f"record {i} meniscus fields {names(m.GetCellData())}")
            nm = m.GetNumberOfCells()
            check(sum(values(g.GetPointData().GetArray("menisci"))) == 2 * nm, f"record {i}: menisci per particle")
            box = read(os.path.join(vdir, entries["cell"][i]["file"]))
            check(box.GetNumberOfCells() == 12, f"record {i}: cell edges {box.GetNumberOfCells()}")
            if e["phase"] == "prepared":
                check(nm == 0, f"the dry prepared sample has {nm} menisci")  # wetting before_loading
                continue
            vol = values(m.GetCellData().GetArray("liquid_volume"))
            d1 = values(m.GetCellData().GetArray("delta1_deg"))
            d2 = values(m.GetCellData().GetArray("delta2_deg"))
            st = values(m.GetCellData().GetArray("stretched"))
            gap = values(m.GetCellData().GetArray("gap"))
            force = values(m.GetCellData().GetArray("capillary_force"))
            check(nm > 0, f"record {i}: no menisci in a wet test")
            check(all(v > 0 for v in vol) and all(f > 0 for f in force), f"record {i}: volumes/forces not positive")
            check(all(0 < a < 90 for a in d1) and all(0 < a < 90 for a in d2), f"record {i}: filling angles out of (0, 90)")
            check(all((s == 1) == (gp > 0) for s, gp in zip(st, gap)), f"record {i}: stretched flag vs gap")
            # The run's own record at this strain: the csv holds the double (shortest round-trip form),
            # the .pvd 10 significant digits; records are 0.005 apart.
            row = next((r for s, r in strains_csv if abs(s - float(e["strain"])) <= 1e-10), None)
            if row is None:
                check(False, f"record {i}: no csv row at strain {e['strain']}")
                continue
            compared += 1
            check(nm == int(row["menisci"]), f"record {i}: {nm} menisci, csv {row['menisci']}")
            void = lx * ly * lz - sum(4 / 3 * math.pi * r ** 3 for r in radius)
            sr = sum(vol) / void
            # csv prints S_r with 6 significant digits: 5e-6 relative rounding, bound 1e-5.
            check(abs(sr - float(row["saturation"])) <= 1e-5 * float(row["saturation"]),
                  f"record {i}: sum V / void = {sr:.7g}, csv S_r {row['saturation']}")
            # Contacts: the csv counts them in the record step's force pass, the frame after its
            # integration; one step changes a handful of a few hundred.
            z_csv = float(row["coordination"]) * 300 / 2
            check(abs(c.GetNumberOfCells() - z_csv) <= 0.02 * z_csv + 1, f"record {i}: {c.GetNumberOfCells()} contacts, csv {z_csv}")
        check(compared == 5, f"{compared} loading records compared with the csv")
        print(f"triaxial: 6 records; last: {nm} menisci, S_r {sr:.6g} (csv {row['saturation']})")

        # Isotropic with a step interval: compaction records, then the prepared sample.
        idir = os.path.join(work, "iso")
        p = subprocess.run([run, "isotropic", "--particles", "300", "--pressure", "10kPa", "--vtk", idir,
                            "--vtk-every", "2000"], capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"isotropic exit {p.returncode}: {p.stderr[-300:]}")
        e = series(idir, "particles")
        steps = [int(x["step"]) for x in e]
        check(len(e) >= 3 and e[-1]["phase"] == "prepared" and all(x["phase"] == "compaction" for x in e[:-1]),
              f"isotropic phases {[x['phase'] for x in e]}")
        check(all(b - a >= 2000 for a, b in zip(steps[:-2], steps[1:-1])), f"isotropic steps {steps}")

        # Bad input: one line, exit 2.
        for args, word in ((["--vtk-every", "0.7"], "--vtk-every"), (["--vtk-every", "abc"], "--vtk-every")):
            p = subprocess.run([run, "triaxial", "--particles", "300", "--vtk", os.path.join(work, "bad")] + args,
                               capture_output=True, text=True, timeout=60)
            check(p.returncode == 2 and word in p.stderr and p.stderr.count("\n") == 1, f"{args}: {p.returncode} {p.stderr!r}")
    print(f"{len(failures)} failed" if failures else "vtk readback: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
