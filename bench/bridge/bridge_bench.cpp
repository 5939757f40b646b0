// bridge_bench: speed and accuracy of the bridge solvers over a fixed set of physical bridges.
//
// Bridges: r in {1, 2, 5, 10}, theta in {0, 20, 40, 60, 80} deg, u* in {0, 10, 100, 1e3, 1e4};
// for each (r, theta, u*) four delta1 along the stable branch, at fractions 0, 1/3, 2/3, 0.999 of the
// way from rupture to contact (or, when no contact bridge exists, to the last physical delta1).
// Truth: Method::arclength at rel_tol 1e-15 (long double RK7(8), independent of Eq. 6).
// Errors: over every output of every bridge (d*, V*, F*, S*, pi_rr, pi_zz, delta2, E*, neck, z_f);
// relative, except d* (relative to z_f, since d* passes through 0 at contact) and E* (relative to
// S* + |u* V*|, since E* is a difference of those terms and passes through 0).
//
// Timing: single thread; per bridge the best of 5 batches of >= 1 ms of repeated solves; the table
// gives the median and p95 of that per-bridge time over the bridge set.
//
// Usage: bridge_bench [--quick] [--json] [--csv PATH]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bridge/bridge.h"

using namespace pendular::bridge;

namespace {

struct Bridge {
  double r, theta_deg, ustar, delta1_deg;
  BridgeState truth;
};

struct Config {
  std::string method, setting;
  SolveOptions opts;
  int stride = 1;  // use every stride-th bridge (slow settings)
};

struct Row {
  std::string method, setting;
  int n = 0;
  double median_us = 0, p95_us = 0, max_rel_err = 0, median_rel_err = 0;
  std::string worst;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

// Per-output errors of `a` against `t`; returns the names alongside for the worst-case report.
void output_errors(const BridgeState& a, const BridgeState& t, std::vector<double>& errs,
                   double& worst, std::string& worst_name, const Bridge& b) {
  auto rel = [](double x, double y, double scale) { return std::abs(x - y) / scale; };
  const double escale = t.sstar + std::abs(t.ustar * t.vstar);
  const struct {
    const char* name;
    double e;
  } e[] = {
      {"dstar", rel(a.dstar, t.dstar, std::max(std::abs(t.dstar), t.zf))},
      {"vstar", rel(a.vstar, t.vstar, std::abs(t.vstar))},
      {"fstar", rel(a.fstar, t.fstar, std::abs(t.fstar))},
      {"sstar", rel(a.sstar, t.sstar, t.sstar)},
      {"pi_rr", rel(a.pi_rr, t.pi_rr, t.pi_rr)},
      {"pi_zz", rel(a.pi_zz, t.pi_zz, t.pi_zz)},
      {"delta2", rel(a.delta2_rad, t.delta2_rad, t.delta2_rad)},
      {"estar", rel(a.estar, t.estar, std::max(std::abs(t.estar), escale))},
      {"neck", rel(a.neck_radius, t.neck_radius, t.neck_radius)},
      {"zf", rel(a.zf, t.zf, t.zf)},
  };
  for (const auto& x : e) {
    const double v = std::isfinite(x.e) ? x.e : 1e300;
    errs.push_back(v);
    if (v > worst) {
      worst = v;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s@r=%g,th=%g,u=%g,d1=%.4g", x.name, b.r, b.theta_deg, b.ustar,
                    b.delta1_deg);
      worst_name = buf;
    }
  }
}

std::vector<Bridge> make_bridges(bool quick) {
  std::vector<double> rs{1, 2, 5, 10}, ths{0, 20, 40, 60, 80}, us{0, 10, 100, 1e3, 1e4};
  if (quick) {
    rs = {1, 5};
    ths = {0, 40};
    us = {10, 1e3};
  }
  constexpr double kDeg = 3.14159265358979323846 / 180;
  std::vector<Bridge> out;
  SolveOptions truth;
  truth.method = Method::arclength;
  truth.rel_tol = 1e-15;
  for (double r : rs)
    for (double th : ths)
      for (double u : us) {
        const RuptureResult rup = rupture(r, th, u);
        if (rup.status != Status::ok) continue;
        const double a = rup.delta1_rupture_rad;
        double b;
        const AtDistanceResult c = contact(r, th, u);
        if (c.status == Status::ok) {
          b = c.bridge.delta1_rad;
        } else {  // last physical delta1 on the stable branch (bisection on the flag)
          double lo = a, hi = (90 - th) * kDeg;
          if (solve_rad(r, th * kDeg, u, hi).physical) lo = hi;
          for (int i = 0; i < 100 && lo < hi; ++i) {
            const double m = 0.5 * (lo + hi);
            (solve_rad(r, th * kDeg, u, m).physical ? lo : hi) = m;
          }
          b = lo;
        }
        // t = 0 is rupture; t = 0.999 stops just short of contact, where d* ~ 1e-18 and the
        // physical flag (d* >= 0) would depend on rounding, making the set non-reproducible.
        for (double t : {0.0, 1.0 / 3, 2.0 / 3, 0.999}) {
          const double d1 = a + (b - a) * t;
          Bridge br{r, th, u, d1 / kDeg, {}};
          if (br.delta1_deg > 90 - th) br.delta1_deg = 90 - th;
          if (!solve(r, th, u, br.delta1_deg).physical) continue;
          br.truth = solve(r, th, u, br.delta1_deg, truth);
          if (br.truth.ok() && br.truth.physical) out.push_back(br);
        }
      }
  return out;
}

// Per-call time of one solve: best of `batches` batches, each repeating it until >= 1 ms.
double time_solve(const Bridge& b, const SolveOptions& o, int batches) {
  double best = 1e300, sink = 0;
  for (int batch = 0; batch < batches; ++batch) {
    int reps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto t1 = t0;
    do {
      sink += solve(b.r, b.theta_deg, b.ustar, b.delta1_deg, o).vstar;
      ++reps;
      t1 = std::chrono::steady_clock::now();
    } while (std::chrono::duration<double>(t1 - t0).count() < 1e-3);
    best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count() / reps);
  }
  if (sink == 12345.678) std::printf(" ");
  return best;
}

// All configurations are timed bridge by bridge, back to back, so that every method sees the same
// machine load (the machine is shared); per bridge the best of 5 batches (3 for calls > 1 ms).
std::vector<Row> run_all(const std::vector<Config>& cfgs, const std::vector<Bridge>& bridges,
                         std::vector<std::vector<double>>& times) {
  const std::size_t nc = cfgs.size();
  std::vector<Row> rows(nc);
  std::vector<std::vector<double>> errs(nc);
  std::vector<double> worst(nc, -1);
  times.assign(nc, {});
  for (std::size_t c = 0; c < nc; ++c) {
    rows[c].method = cfgs[c].method;
    rows[c].setting = cfgs[c].setting;
  }
  for (std::size_t i = 0; i < bridges.size(); ++i) {
    const Bridge& b = bridges[i];
    for (std::size_t c = 0; c < nc; ++c) {
      if (i % static_cast<std::size_t>(cfgs[c].stride) != 0) {
        times[c].push_back(-1);  // not run: keeps indices aligned across configurations
        continue;
      }
      const auto tw = std::chrono::steady_clock::now();
      const BridgeState s = solve(b.r, b.theta_deg, b.ustar, b.delta1_deg, cfgs[c].opts);
      const double warm = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
      times[c].push_back(time_solve(b, cfgs[c].opts, warm > 1e-3 ? 3 : 5));
      output_errors(s, b.truth, errs[c], worst[c], rows[c].worst, b);
      ++rows[c].n;
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> t;
    for (double x : times[c])
      if (x >= 0) t.push_back(x);
    rows[c].median_us = quantile(t, 0.5);
    rows[c].p95_us = quantile(t, 0.95);
    rows[c].max_rel_err = worst[c];
    rows[c].median_rel_err = quantile(errs[c], 0.5);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, json = false;
  std::string csv = "bridge_bench.csv";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--json] [--csv PATH]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Bridge> bridges = make_bridges(quick);
  std::vector<Config> cfgs;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    Config c;
    c.method = "fast";
    c.setting = "rel_tol=" + std::string(tol == 1e-6 ? "1e-6" : tol == 1e-8 ? "1e-8" : tol == 1e-10 ? "1e-10" : "1e-12");
    c.opts.rel_tol = tol;
    cfgs.push_back(c);
  }
  for (double tol : {1e-8, 1e-12}) {  // candidate: arc-length ODE (long double RK7(8))
    Config c;
    c.method = "arclength";
    c.setting = tol == 1e-8 ? "rel_tol=1e-8" : "rel_tol=1e-12";
    c.opts.method = Method::arclength;
    c.opts.rel_tol = tol;
    cfgs.push_back(c);
  }
  const std::vector<std::pair<double, const char*>> dzs =
      quick ? std::vector<std::pair<double, const char*>>{{2e-4, "dz=2e-4"}, {2e-5, "dz=2e-5"}}
            : std::vector<std::pair<double, const char*>>{
                  {2e-4, "dz=2e-4"}, {2e-5, "dz=2e-5"}, {2e-6, "dz=2e-6"}, {2e-7, "dz=2e-7"}};
  for (auto [dz, name] : dzs) {
    Config c;
    c.method = "reference";
    c.setting = name;
    c.opts.method = Method::reference;
    c.opts.dz = dz;
    c.stride = dz < 1e-6 ? 4 : 1;  // 2e-7 is slow: every 4th bridge
    cfgs.push_back(c);
  }
  std::vector<std::vector<double>> times;
  const std::vector<Row> rows = run_all(cfgs, bridges, times);
  if (json)
    for (const Row& r : rows)
      std::printf("{\"method\": \"%s\", \"setting\": \"%s\", \"median_us\": %.6g, \"p95_us\": %.6g, "
                  "\"max_rel_err\": %.3e, \"median_rel_err\": %.3e}\n",
                  r.method.c_str(), r.setting.c_str(), r.median_us, r.p95_us, r.max_rel_err,
                  r.median_rel_err);
  if (!json) {
    std::printf("bridge_bench: %zu physical bridges (%s set), truth = arclength rel_tol 1e-15\n",
                bridges.size(), quick ? "quick" : "full");
    std::printf("%-10s %-14s %5s %11s %11s %11s %11s  %s\n", "method", "setting", "n", "median_us",
                "p95_us", "max_rel_err", "med_rel_err", "worst output");
    for (const Row& r : rows)
      std::printf("%-10s %-14s %5d %11.3f %11.3f %11.2e %11.2e  %s\n", r.method.c_str(),
                  r.setting.c_str(), r.n, r.median_us, r.p95_us, r.max_rel_err, r.median_rel_err,
                  r.worst.c_str());
    int fi = -1, ri = -1;
    for (std::size_t c = 0; c < rows.size(); ++c) {
      if (rows[c].method == "fast" && rows[c].setting == "rel_tol=1e-10") fi = static_cast<int>(c);
      if (rows[c].method == "reference" && rows[c].setting == "dz=2e-6") ri = static_cast<int>(c);
    }
    if (fi >= 0 && ri >= 0) {
      std::vector<double> ratio;  // per bridge, measured back to back
      for (std::size_t i = 0; i < bridges.size(); ++i)
        ratio.push_back(times[ri][i] / times[fi][i]);
      std::printf("speed-up fast(1e-10) vs reference(2e-6): ratio of medians %.0fx, ratio of p95 %.0fx, "
                  "per-bridge ratio: median %.0fx, min %.1fx\n",
                  rows[ri].median_us / rows[fi].median_us, rows[ri].p95_us / rows[fi].p95_us,
                  quantile(ratio, 0.5), quantile(ratio, 0.0));
    }
  }
  if (FILE* fp = std::fopen(csv.c_str(), "w")) {
    std::fprintf(fp, "method,setting,n,median_us,p95_us,max_rel_err,median_rel_err,worst\n");
    for (const Row& r : rows)
      std::fprintf(fp, "%s,%s,%d,%.6g,%.6g,%.3e,%.3e,\"%s\"\n", r.method.c_str(), r.setting.c_str(),
                   r.n, r.median_us, r.p95_us, r.max_rel_err, r.median_rel_err, r.worst.c_str());
    std::fclose(fp);
  } else {
    std::fprintf(stderr, "cannot write %s\n", csv.c_str());
    return 1;
  }
  return 0;
}
