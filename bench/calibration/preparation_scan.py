#!/usr/bin/python3
"""The calibration curve of the sample preparation (docs/calibration.md).

For each value of one preparation parameter and each seed, runs with `pendular-run`:
  * two dry triaxial compressions, sigma3 = 10 and 20 kPa, to --max-strain (peak strength),
  * one wet start at sigma3 = 20 kPa, theta = 0, u_c = 20 kPa, menisci contacts_then_stretched
    formed before loading (the paper's Table 2 cell of 3.76 %): its S_r at the start of loading,
and prints per value: porosity and coordination at the start of loading (20 kPa), the peak
friction angle of each test and the strain at the 20 kPa peak (flagged when the peak is the last
record), the Mohr-Coulomb angle over the two confining pressures with c = 0 (the dry fit: per
seed, then mean and standard error over seeds, and pooled over every seed's points), the free
two-point fit (phi, c) for comparison, and S_r / 3.76 %.

Usage:
  bench/calibration/preparation_scan.py [-b BUILD] [-n 2000] [--seeds 1,2,3] [--max-strain 0.1]
      (--compaction-friction 0,1,2 | --preparation paper,dense,loose | --flag NAME --values A,B,...)
      [--extra "--inertial-number 1e-3"] [--jobs 1] [--json OUT.json]
  bench/calibration/preparation_scan.py --from-json RUNS.json[,MORE.json]
      prints the table from recorded runs (what --json wrote) without running anything
Every run's JSON summary is kept in --json (one object per run) when asked.
"""
import argparse
import json
import math
import os
import shlex
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

PAPER_PHI_DEG = 30.1
PAPER_SR_0DEG_20KPA = 3.76  # %, Table 2


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        tail = p.stderr.strip().splitlines()[-1:] or ["(no stderr)"]
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, tail[0]))
    s = json.loads(p.stdout)["summary"]
    s["_wall_process_s"] = wall
    return s


def mohr_coulomb(points):
    """Least-squares fit of sigma1 = Kp sigma3 + 2 c sqrt(Kp) over (sigma3, sigma1) points (Pa):
    returns (phi_deg, c_pa)."""
    n = len(points)
    sx = sum(p[0] for p in points)
    sy = sum(p[1] for p in points)
    sxx = sum(p[0] * p[0] for p in points)
    sxy = sum(p[0] * p[1] for p in points)
    kp = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    b = (sy - kp * sx) / n
    phi = math.degrees(math.asin((kp - 1) / (kp + 1)))
    return phi, b / (2 * math.sqrt(kp))


def mohr_coulomb_c0(points):
    """Least-squares fit of sigma1 = Kp sigma3 through the origin (c = 0, a dry sample): phi_deg."""
    kp = sum(p[0] * p[1] for p in points) / sum(p[0] * p[0] for p in points)
    return math.degrees(math.asin((kp - 1) / (kp + 1)))


def mean_se(xs):
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, float("nan")
    var = sum((x - m) ** 2 for x in xs) / (len(xs) - 1)
    return m, math.sqrt(var / len(xs))


def print_table(flag, values, seeds_of, results, max_strain, wet):
    print("%-10s %5s %8s %6s %7s %7s %8s %14s %8s %16s %8s" %
          (flag.lstrip("-"), "seeds", "porosity", "Z", "phi10", "phi20", "eps_pk20", "phiMC(c=0)+-se", "pooled",
           "free fit phi(+-se), c", "Sr/3.76"))
    for v in values:
        seeds = seeds_of(v)
        por, z, p10, p20, pc0, pmc, cmc, epk, sr = [], [], [], [], [], [], [], [], []
        last = 0
        allpts = []
        for seed in seeds:
            d20, d10 = results[(v, seed, "20kPa", "dry")], results[(v, seed, "10kPa", "dry")]
            por.append(d20["porosity_initial"])
            z.append(d20["contacts_per_particle"])
            p10.append(d10["phi_peak_deg"])
            p20.append(d20["phi_peak_deg"])
            epk.append(d20["strain_at_peak"])
            for d in (d10, d20):
                if d["strain_at_peak"] >= float(max_strain) - 0.0015:
                    last += 1
            pts = [(10e3, 10e3 + d10["peak_q_pa"]), (20e3, 20e3 + d20["peak_q_pa"])]
            allpts += pts
            pc0.append(mohr_coulomb_c0(pts))
            phi, c = mohr_coulomb(pts)
            pmc.append(phi)
            cmc.append(c)
            if wet and (v, seed, "20kPa", "wet") in results:
                sr.append(100 * results[(v, seed, "20kPa", "wet")]["saturation"] / PAPER_SR_0DEG_20KPA)
        m = lambda xs: mean_se(xs)[0]
        c0_m, c0_se = mean_se(pc0)
        se = ("+-%.2f" % c0_se) if c0_se == c0_se else "      "
        free_m, free_se = mean_se(pmc)
        print("%-10s %5d %8.4f %6.3f %7.2f %7.2f %8.4f %8.2f%6s %8.2f %7.2f%s, %5.0f Pa %8s%s" %
              (v, len(seeds), m(por), m(z), m(p10), m(p20), m(epk), c0_m, se, mohr_coulomb_c0(allpts), free_m,
               ("+-%.2f" % free_se) if free_se == free_se else "", m(cmc), ("%.3f" % m(sr)) if sr else "-",
               "  (%d peak(s) at the last record)" % last if last else ""))
        if len(seeds) > 1:
            print("%-10s   per seed %s: phi20 %s; phiMC(c=0) %s; free fit phi %s; Sr/3.76 %s" %
                  ("", ",".join(str(x) for x in seeds), " ".join("%.2f" % x for x in p20),
                   " ".join("%.2f" % x for x in pc0), " ".join("%.2f" % x for x in pmc),
                   " ".join("%.3f" % x for x in sr)))
    print("(paper: phi = %.1f deg dry; S_r = %.2f %% at theta 0, u_c 20 kPa, Table 2)" % (PAPER_PHI_DEG,
                                                                                          PAPER_SR_0DEG_20KPA))


def from_json(files):
    results, meta = {}, {}
    for f in files.split(","):
        with open(f) as fh:
            for r in json.load(fh):
                key = (r["value"], r["seed"], r["confining"], r["kind"])
                results[key] = r["summary"]
                meta.setdefault("flag", r.get("flag", "--compaction-friction"))
                meta.setdefault("max_strain", r.get("max_strain", "0.1"))
                meta.setdefault("particles", r.get("particles"))
    values = sorted({k[0] for k in results}, key=lambda x: (float(x) if x.replace(".", "", 1).isdigit() else 1e9, x))
    seeds_of = lambda v: sorted({k[1] for k in results if k[0] == v and k[3] == "dry"})
    print("preparation_scan: recorded runs from %s (%s particles, dry to %s axial strain)" %
          (files, meta["particles"], meta["max_strain"]))
    print_table(meta["flag"], values, seeds_of, results, meta["max_strain"], True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-b", "--build", default="build")
    ap.add_argument("-n", "--particles", type=int, default=2000)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--max-strain", default="0.1")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--from-json", help="print the table from recorded runs (comma-separated files) and exit")
    g.add_argument("--compaction-friction")
    g.add_argument("--preparation")
    g.add_argument("--flag", help="any pendular-run flag, with --values")
    ap.add_argument("--values")
    ap.add_argument("--extra", default="", help="more pendular-run flags for every run")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (the machine has 2 cores)")
    ap.add_argument("--json", help="write every run's summary here")
    ap.add_argument("--no-wet", action="store_true", help="skip the S_r runs")
    a = ap.parse_args()
    if a.from_json:
        from_json(a.from_json)
        return

    exe = os.path.join(a.build, "bin", "pendular-run")
    if not os.access(exe, os.X_OK):
        sys.exit("preparation_scan: %s not found: build first" % exe)
    if a.compaction_friction is not None:
        flag, values = "--compaction-friction", a.compaction_friction
    elif a.preparation is not None:
        flag, values = "--preparation", a.preparation
    else:
        if not a.values:
            sys.exit("preparation_scan: --flag needs --values")
        flag, values = a.flag, a.values
    values = values.split(",")
    seeds = [int(s) for s in a.seeds.split(",")]
    extra = shlex.split(a.extra)

    def base(v, seed, s3):
        return [exe, "triaxial", "--particles", str(a.particles), "--seed", str(seed), "--confining", s3,
                flag, v] + extra

    tasks = []
    for v in values:
        for seed in seeds:
            for s3 in ("20kPa", "10kPa"):
                tasks.append(((v, seed, s3, "dry"), base(v, seed, s3) + ["--max-strain", a.max_strain]))
            if not a.no_wet:
                tasks.append(((v, seed, "20kPa", "wet"),
                              base(v, seed, "20kPa") + ["--max-strain", "0.001", "--suction", "20kPa", "--theta", "0",
                                                        "--menisci", "contacts_then_stretched"]))
    print("preparation_scan: %d particles, seeds %s, %s in {%s}, dry to %s axial strain%s; %d runs" %
          (a.particles, a.seeds, flag, ",".join(values), a.max_strain, (" (" + a.extra + ")") if a.extra else "",
           len(tasks)), file=sys.stderr)
    t0 = time.time()
    results = {}
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futs = {pool.submit(run, cmd): key for key, cmd in tasks}
        for f, key in futs.items():
            results[key] = f.result()
            r = results[key]
            print("  %s: %.1f s, phi %.2f deg, porosity %.4f, Sr %.4f %%" %
                  (key, r["_wall_process_s"], r["phi_peak_deg"], r["porosity_initial"], 100 * r["saturation"]),
                  file=sys.stderr)
    if a.json:
        with open(a.json, "w") as f:
            json.dump([{"value": k[0], "seed": k[1], "confining": k[2], "kind": k[3], "flag": flag,
                        "particles": a.particles, "max_strain": a.max_strain, "extra": a.extra, "summary": r}
                       for k, r in results.items()], f, indent=1)

    print_table(flag, values, lambda v: seeds, results, a.max_strain, not a.no_wet)
    print("wall %.0f s for %d runs" % (time.time() - t0, len(tasks)))


if __name__ == "__main__":
    main()
