#!/usr/bin/python3
"""Does the dry peak angle depend on sigma3, and is it the preparation or the contacts?
(docs/calibration.md, "Why the free fit's c is negative").

For each seed, two pairs of dry triaxial compressions at sigma3 = 10 and 20 kPa:
  * own:    each sample compacted from the seed's loose cloud to its own sigma3 (the default
            preparation, what every protocol does);
  * common: one sample, compacted to --prep-pressure (default 10 kPa) with the default preparation
            and saved (`pendular-run isotropic --save`), then brought to each sigma3 at the loading
            friction and loaded: the same grains, the same fabric, only sigma3 differs.
If the rise of the peak angle from 10 to 20 kPa were the preparation's doing, the common pairs would
not show it. --young changes the contact stiffness of every run (Table 1: 50 MPa): with
kn = 2 Y R1 R2 / (R1 + R2) the dimensionless stiffness level is about Y / sigma3.

--sr adds per seed the wet start of Table 2's theta = 0, u_c = 20 kPa cell (sigma3 = 20 kPa,
menisci contacts_then_stretched formed on the dry sample): its S_r over the paper's 3.76 %.

Prints per seed phi_peak at 10 and 20 kPa, their difference, porosity and contacts per particle at
the start of loading; per variant the mean difference and its standard error, the free two-point
Mohr-Coulomb fit (phi, c) and the c = 0 fit, over every seed's peaks.

Usage:
  bench/calibration/sigma3_pairs.py [-b BUILD] [-n 2000] [--seeds 1,2,3] [--max-strain 0.05]
      [--inertial-number 1e-3] [--young 50e6] [--prep-pressure 10e3] [--variants own,common]
      [--sr] [--jobs 2] [--json OUT.json]
  bench/calibration/sigma3_pairs.py --from-json RUNS.json[,MORE.json]
      prints the tables of recorded runs (what --json wrote, or a list of such records)
"""
import argparse
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

from preparation_scan import PAPER_SR_0DEG_20KPA, mean_se, mohr_coulomb, mohr_coulomb_c0, run

SIGMA3_PA = (10e3, 20e3)


def spec(a, seed, sigma3_pa, packing_text=None, wet=False):
    """The triaxial's ExperimentSpec (protobuf JSON mapping) for `pendular-run job`. wet: the start of
    the Table 2 cell theta = 0, u_c = 20 kPa (menisci formed on the dry sample, loaded to 0.1 %)."""
    scene = {"material": {"young_pa": a.young}}
    prep = {}
    if packing_text is None:
        scene.update({"particles": a.particles, "seed": seed})
    else:
        scene["packing"] = {"content": packing_text, "name": "seed%d_%gPa.xyzr" % (seed, a.prep_pressure)}
        prep = {"preset": "custom", "compaction_friction_deg": 30}  # re-balanced at the loading friction
    out = {"scene": scene, "preparation": prep, "threads": 1,
           "triaxial": {"confining_pa": sigma3_pa, "max_axial_strain": float(a.max_strain),
                        "inertial_number": a.inertial_number}}
    if wet:
        out["fluid"] = {"menisci": "contacts_then_stretched", "theta_deg": 0, "suction_pa": 20e3}
        out["triaxial"].update({"max_axial_strain": 0.001, "wetting": "before_loading"})
    return out


def print_table(rows, meta):
    cf = meta.get("compaction_friction_deg")
    print("sigma3_pairs: %s particles, dry to %s axial strain, I = %g, Y = %g Pa, common sample at %g Pa, %s" %
          (meta["particles"], meta["max_strain"], meta["inertial_number"], meta["young"], meta["prep_pressure"],
           "compaction friction %g deg" % cf if cf is not None else "the paper preset"))
    print("%-7s %4s %7s %7s %6s %8s %8s %6s %6s %8s" %
          ("variant", "seed", "phi10", "phi20", "dphi", "n10", "n20", "Z10", "Z20", "Sr/3.76"))
    for variant in meta["variants"]:
        seeds = sorted({k[1] for k in rows if k[0] == variant and k[2] != "sr"})
        dphi, pts, sr = [], [], []
        for seed in seeds:
            r10, r20 = rows[(variant, seed, SIGMA3_PA[0])], rows[(variant, seed, SIGMA3_PA[1])]
            d = r20["phi_peak_deg"] - r10["phi_peak_deg"]
            dphi.append(d)
            pts += [(s3, s3 + r["peak_q_pa"]) for s3, r in ((SIGMA3_PA[0], r10), (SIGMA3_PA[1], r20))]
            wet = rows.get((variant, seed, "sr"))
            if wet:
                sr.append(100 * wet["saturation"] / PAPER_SR_0DEG_20KPA)
            print("%-7s %4d %7.2f %7.2f %+6.2f %8.4f %8.4f %6.3f %6.3f %8s" %
                  (variant, seed, r10["phi_peak_deg"], r20["phi_peak_deg"], d, r10["porosity_initial"],
                   r20["porosity_initial"], r10["contacts_per_particle"], r20["contacts_per_particle"],
                   "%.3f" % sr[-1] if wet else "-"))
        if not seeds:
            continue
        m, se = mean_se(dphi)
        phi, c = mohr_coulomb(pts)
        print("%-7s all  dphi %+.2f +- %.2f deg (mean +- se, %d seeds); free fit phi %.2f deg, c %.0f Pa; "
              "c = 0 fit phi %.2f deg%s" % (variant, m, se, len(seeds), phi, c, mohr_coulomb_c0(pts),
                                           "; Sr/3.76 %.3f" % mean_se(sr)[0] if sr else ""))
    print("(paper: phi = 30.1 deg dry, the same at both sigma3; S_r = %.2f %% at theta 0, u_c 20 kPa, Table 2)" %
          PAPER_SR_0DEG_20KPA)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-b", "--build", default="build")
    ap.add_argument("-n", "--particles", type=int, default=2000)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--max-strain", default="0.05")
    ap.add_argument("--inertial-number", type=float, default=1e-3)
    ap.add_argument("--young", type=float, default=50e6, help="contact Y of the triaxials, Pa (Table 1: 50e6)")
    ap.add_argument("--prep-pressure", type=float, default=10e3, help="the common sample's pressure, Pa")
    ap.add_argument("--variants", default="own,common")
    ap.add_argument("--sr", action="store_true",
                    help="also the wet start of Table 2's theta = 0, u_c = 20 kPa cell at 20 kPa: S_r / 3.76 %%")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (the machine has 2 cores)")
    ap.add_argument("--json", help="write every run's summary here")
    ap.add_argument("--from-json", help="print the table of recorded runs and exit")
    a = ap.parse_args()
    if a.from_json:
        for path in a.from_json.split(","):
            with open(path) as f:
                recs = json.load(f)
            for rec in recs if isinstance(recs, list) else [recs]:  # a list: several recorded sets
                print_table({(r["variant"], r["seed"], r["sigma3_pa"]): r["summary"] for r in rec["runs"]}, rec["meta"])
                print()
        return
    exe = os.path.join(a.build, "bin", "pendular-run")
    if not os.access(exe, os.X_OK):
        sys.exit("sigma3_pairs: %s not found: build first" % exe)
    variants = a.variants.split(",")
    if not set(variants) <= {"own", "common"}:
        sys.exit("sigma3_pairs: --variants takes own and/or common")
    seeds = [int(s) for s in a.seeds.split(",")]
    t0 = time.time()
    rows = {}
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        packings = {}
        if "common" in variants:
            futs = {}
            for seed in seeds:
                path = os.path.join(tmp, "seed%d.xyzr" % seed)
                futs[seed] = pool.submit(run, [exe, "isotropic", "--particles", str(a.particles), "--seed",
                                               str(seed), "--pressure", "%gPa" % a.prep_pressure, "--young", "%.17gPa" % a.young,
                                               "--threads", "1", "--save", path])
                packings[seed] = path
            for seed, f in futs.items():
                f.result()
                with open(packings[seed]) as fh:
                    packings[seed] = fh.read()
        futs = {}
        for variant in variants:
            for seed in seeds:
                for s3 in SIGMA3_PA:
                    path = os.path.join(tmp, "%s_%d_%g.json" % (variant, seed, s3))
                    with open(path, "w") as fh:
                        json.dump(spec(a, seed, s3, packings[seed] if variant == "common" else None), fh)
                    futs[(variant, seed, s3)] = pool.submit(run, [exe, "job", "--spec", path])
                if a.sr:
                    path = os.path.join(tmp, "%s_%d_sr.json" % (variant, seed))
                    with open(path, "w") as fh:
                        json.dump(spec(a, seed, 20e3, packings[seed] if variant == "common" else None, wet=True), fh)
                    futs[(variant, seed, "sr")] = pool.submit(run, [exe, "job", "--spec", path])
        for key, f in futs.items():
            rows[key] = f.result()
            print("  %s: %.1f s, phi %.2f deg" % (key, rows[key]["_wall_process_s"], rows[key]["phi_peak_deg"]),
                  file=sys.stderr)
    meta = {"particles": a.particles, "max_strain": a.max_strain, "inertial_number": a.inertial_number,
            "young": a.young, "prep_pressure": a.prep_pressure, "variants": variants}
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"meta": meta, "runs": [{"variant": k[0], "seed": k[1], "sigma3_pa": k[2], "summary": r}
                                              for k, r in rows.items()]}, f, indent=1)
    print_table(rows, meta)
    print("wall %.0f s for %d triaxials" % (time.time() - t0, len(rows)))


if __name__ == "__main__":
    main()
