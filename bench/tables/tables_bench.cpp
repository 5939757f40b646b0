// tables_bench: build time, size, accuracy and lookup speed of scene bridge tables.
//
//   tables_bench [--json] [--points N] [--seed S]     the paper's scene, blanket, targets
//   tables_bench --gradings [--json] [--points N]      Dmax/Dmin = 3, 10, 20 at three suctions
//   tables_bench --sweep N [--seed S] [--json]         N random scenes over issue 13's domain
//
// Scene: the paper's (theta = 20 deg, Rmin = 0.0145 mm, Rmax = 0.0435 mm, u_c = 20 kPa,
// gamma = 0.073 N/m). Gradings: linear by mass with the paper's D50 = 0.058 mm (Rmin = D50 /
// (1 + q), Rmax = q Rmin), theta = 20 deg. Sweep: theta in [0, 85] deg, Dmax/Dmin in [1, 20],
// R in [1, 500] um, u_c in [100 Pa, 10 MPa], log-uniform but theta. Every number printed is
// measured in this run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "tables/table.h"
#include "tables/column.h"
#include "tables/table_data.h"

using namespace pendular::tables;

namespace {

double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TableSpec paper_scene(double acc) {
  TableSpec s;
  s.theta_deg = 20;
  s.rmin_m = 0.0145e-3;
  s.rmax_m = 0.0435e-3;
  s.suctions_pa = {20e3};
  s.gamma_n_per_m = 0.073;
  s.rel_accuracy = acc;
  return s;
}

BridgeTable must_build(const TableSpec& s, int threads) {
  InputError e;
  auto t = BridgeTable::build(s, threads, {}, &e);
  if (!t) {
    std::fprintf(stderr, "build failed: %s %s\n", e.field.c_str(), e.message.c_str());
    std::exit(1);
  }
  return *t;
}

// Median single-thread lookup time over random in-domain points (precomputed, so only the
// lookup is timed); the sum of forces keeps the compiler from dropping the calls.
double lookup_median_ns(const BridgeTable& t, std::uint64_t seed, double* checksum, double* cpu_median,
                        bool force_only = false) {
  struct Q {
    double r, u, d;
  };
  std::vector<Q> q;
  std::uint64_t x = seed;
  auto uni = [&] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  while (q.size() < 4096) {
    const double r = 1 + (t.r_max() - 1) * uni();
    const double u = t.ustar_min() + (t.ustar_max() - t.ustar_min()) * uni();
    if (!t.in_domain(r, u)) continue;
    q.push_back({r, u, uni() * t.rupture_distance(r, u)});
  }
  // Per batch of 4096 lookups: wall time, and this thread's CPU time (which excludes the time
  // the shared machine's scheduler gives to other processes).
  std::vector<double> wall, cpu;
  double sum = 0;
  for (int rep = 0; rep < 301; ++rep) {
    const double c0 = thread_cpu_ns();
    const auto t0 = std::chrono::steady_clock::now();
    if (force_only) {
      for (const Q& p : q) sum += t.lookup_force(p.r, p.u, p.d).fstar;
    } else {
      for (const Q& p : q) sum += t.lookup(p.r, p.u, p.d).fstar;
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_ns();
    wall.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(q.size()));
    cpu.push_back((c1 - c0) / static_cast<double>(q.size()));
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  *checksum = sum;
  *cpu_median = cpu[cpu.size() / 2];
  return wall[wall.size() / 2];
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Build time, size, validation and random-point errors of one scene, one line (and JSON).
void grading_row(double q, double suction, int points, std::uint64_t seed, bool json) {
  TableSpec s;
  s.theta_deg = 20;
  s.rmin_m = 0.058e-3 / (1 + q);
  s.rmax_m = q * s.rmin_m;
  s.suctions_pa = {suction};
  s.rel_accuracy = 1e-4;
  const double t0 = now_s();
  const BridgeTable t = must_build(s, 2);
  const double b = now_s() - t0;
  const AccuracyReport a = measure_accuracy(t, points, seed, 2);
  const BuildStats& st = t.stats();
  double c = 0, lcpu = 0, fcpu = 0;
  lookup_median_ns(t, seed, &c, &lcpu);
  lookup_median_ns(t, seed, &c, &fcpu, true);
  char grid[32];
  std::snprintf(grid, sizeof grid, "%dx%dx%d", st.nr, st.nu, st.ns);
  const double lo = suction * s.rmin_m / s.gamma_n_per_m;
  std::printf("%5.0f %8.0f %7.3g %7.3g %10s %7zu %8.3f %9.3g %9.3g %9.3g %7.1f %6d %5d %6.1f %6.1f\n", q, suction / 1e3,
              lo, lo * q, grid, st.nodes, b, st.max_rel_err, a.max_rel_err_f, a.max_rel_err_v,
              100.0 * a.no_admissible_points / points, a.mask_mismatches, st.mask_mismatches, lcpu, fcpu);
  if (json)
    std::printf("{\"bench\":\"tables_grading\",\"dmax_over_dmin\":%.0f,\"suction_pa\":%.0f,\"theta_deg\":20,"
                "\"ustar_min\":%.4g,\"ustar_max\":%.4g,\"nr\":%d,\"nu\":%d,\"ns\":%d,\"nodes\":%zu,"
                "\"continued_columns\":%zu,\"mixed_cells\":%d,\"build_s_2threads\":%.4f,"
                "\"validation_max_rel_err\":%.4g,\"points\":%d,\"max_rel_err_f\":%.4g,\"max_rel_err_v\":%.4g,"
                "\"no_admissible_points\":%d,\"mask_mismatches\":%d,\"validation_mask_mismatches\":%d,"
                "\"lookup_median_cpu_ns\":%.2f,\"lookup_force_median_cpu_ns\":%.2f}\n",
                q, suction, lo, lo * q, st.nr, st.nu, st.ns, st.nodes, st.continued_columns, st.mixed_cells, b,
                st.max_rel_err, a.points, a.max_rel_err_f, a.max_rel_err_v, a.no_admissible_points,
                a.mask_mismatches, st.mask_mismatches, lcpu, fcpu);
}

int run_gradings(int points, std::uint64_t seed, bool json) {
  std::printf("tables_bench --gradings: theta = 20 deg, linear by mass, D50 = 0.058 mm, target 1e-4, 2 threads\n");
  std::printf("%5s %8s %7s %7s %10s %7s %8s %9s %9s %9s %7s %6s %5s %6s %6s\n", "q", "u_c[kPa]", "u*min",
              "u*max", "grid", "nodes", "build[s]", "valid.err", "F max", "V max", "noadm%", "mism", "vmism",
              "look", "force");
  for (double q : {3.0, 10.0, 20.0})
    for (double suction : {1e3, 20e3, 300e3}) grading_row(q, suction, points, seed, json);
  // Where the admissibility region starts: the radius ratio beyond which the contact bridge at
  // u* = 0 would need delta1 > 90 - theta (bisection on the continued column; it moves to larger
  // r as u* grows).
  std::printf("radius ratio from which the contact bridge at u* = 0 is not admissible:");
  for (double theta : {0.0, 20.0, 40.0, 60.0, 85.0}) {
    double lo = 1, hi = 20;
    for (int it = 0; it < 50; ++it) {
      const double m = 0.5 * (lo + hi);
      const detail::Column c = detail::compute_column(m, theta * 3.14159265358979323846 / 180, 0.0, {1.0});
      (c.ok && c.contact_admissible ? lo : hi) = m;
    }
    std::printf(" %.3f (theta %.0f)", lo, theta);
  }
  std::printf("\n");
  std::printf("(q = Dmax/Dmin; F, V max: relative errors at %d random points (d* uniform below rupture) against "
              "bridge::at_distance where both have a bridge; noadm%%: points answered no_admissible_bridge; mism: "
              "points where table and solver disagree on existence below rupture (vmism: at the build's "
              "validation); look, force: median lookup / lookup_force, ns thread CPU time)\n", points);
  return 0;
}

// Random scenes over issue 13's domain: how many build, how many are refused (u* beyond 2e4),
// how many fail, the worst validation and random-point errors, build times.
int run_sweep(int n, std::uint64_t seed, bool json) {
  std::uint64_t x = seed;
  auto uni = [&] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  int built = 0, refused = 0, failed = 0, over_target = 0;
  double worst_valid = 0, worst_f = 0, worst_v = 0, total_s = 0, max_s = 0;
  std::vector<double> times;
  for (int k = 0; k < n; ++k) {
    TableSpec s;
    s.theta_deg = 85 * uni();
    const double q = std::exp(std::log(20.0) * uni());
    s.rmin_m = 1e-6 * std::exp(std::log(500.0 / q) * uni());
    s.rmax_m = q * s.rmin_m;
    s.suctions_pa = {100 * std::exp(std::log(1e5) * uni())};
    if (auto e = validate(s)) {
      ++refused;
      if (json) std::printf("{\"bench\":\"tables_sweep_scene\",\"k\":%d,\"refused\":\"%s\"}\n", k, e->field.c_str());
      continue;
    }
    InputError e;
    const double t0 = now_s();
    const auto t = BridgeTable::build(s, 2, {}, &e);
    const double b = now_s() - t0;
    if (!t) {
      ++failed;
      std::printf("scene %d FAILED (theta %.2f, q %.3f, Rmin %.4g m, u_c %.4g Pa): %s\n", k, s.theta_deg, q, s.rmin_m,
                  s.suctions_pa[0], e.message.c_str());
      continue;
    }
    ++built;
    times.push_back(b);
    total_s += b;
    max_s = std::max(max_s, b);
    const AccuracyReport a = measure_accuracy(*t, 200, seed + static_cast<std::uint64_t>(k), 2);
    worst_valid = std::max(worst_valid, t->stats().max_rel_err);
    worst_f = std::max(worst_f, a.max_rel_err_f);
    worst_v = std::max(worst_v, a.max_rel_err_v);
    over_target += std::max(a.max_rel_err_f, a.max_rel_err_v) > s.rel_accuracy;
    if (json)
      std::printf("{\"bench\":\"tables_sweep_scene\",\"k\":%d,\"theta_deg\":%.3f,\"dmax_over_dmin\":%.4f,"
                  "\"rmin_m\":%.4g,\"suction_pa\":%.4g,\"build_s\":%.3f,\"nodes\":%zu,\"validation_max_rel_err\":%.3g,"
                  "\"max_rel_err_f\":%.3g,\"max_rel_err_v\":%.3g,\"no_admissible_points\":%d,\"mask_mismatches\":%d}\n",
                  k, s.theta_deg, q, s.rmin_m, s.suctions_pa[0], b, t->nodes(), t->stats().max_rel_err, a.max_rel_err_f,
                  a.max_rel_err_v, a.no_admissible_points, a.mask_mismatches);
  }
  std::sort(times.begin(), times.end());
  const double median = times.empty() ? 0 : times[times.size() / 2];
  std::printf("tables_bench --sweep %d --seed %llu: %d built, %d refused (u* = u_c Rmax / gamma > 2e4), %d failed\n", n,
              static_cast<unsigned long long>(seed), built, refused, failed);
  std::printf("  build, 2 threads: median %.2f s, max %.2f s, total %.1f s\n", median, max_s, total_s);
  std::printf("  worst validation error %.3g; worst at 200 random points per scene: F* %.3g, V* %.3g; scenes "
              "above their 1e-4 target at random points: %d\n",
              worst_valid, worst_f, worst_v, over_target);
  if (json)
    std::printf("{\"bench\":\"tables_sweep\",\"scenes\":%d,\"built\":%d,\"refused\":%d,\"failed\":%d,"
                "\"median_build_s\":%.3f,\"max_build_s\":%.3f,\"worst_validation\":%.3g,\"worst_f\":%.3g,"
                "\"worst_v\":%.3g,\"over_target\":%d}\n",
                n, built, refused, failed, median, max_s, worst_valid, worst_f, worst_v, over_target);
  return failed == 0 && over_target == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false, gradings = false;
  int points = 10000, sweep = 0;
  std::uint64_t seed = 20261212;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--gradings")) gradings = true;
    else if (!std::strcmp(argv[i], "--sweep") && i + 1 < argc) sweep = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: tables_bench [--json] [--points N] [--seed S] | --gradings [--json] [--points N] | "
                           "--sweep N [--seed S] [--json]\n");
      return 2;
    }
  }
  if (gradings) return run_gradings(points, seed, json);
  if (sweep > 0) return run_sweep(sweep, seed, json);

  // 1. Paper scene at 1e-4: 1 and 2 threads (same node data), accuracy, lookup, blob.
  const TableSpec scene = paper_scene(1e-4);
  double t0 = now_s();
  const BridgeTable s1 = must_build(scene, 1);
  const double build1 = now_s() - t0;
  t0 = now_s();
  const BridgeTable s2 = must_build(scene, 2);
  const double build2 = now_s() - t0;
  const std::vector<std::uint8_t> blob = s2.serialize();
  t0 = now_s();
  std::string err;
  const auto back = BridgeTable::deserialize(blob, &err);
  const double load_s = now_s() - t0;
  // Same node data regardless of thread count (the blobs differ only in the recorded stats:
  // build time and thread count), and a bit-identical round trip.
  const bool same = s1.data()->values == s2.data()->values &&
                    s1.data()->log_rupture == s2.data()->log_rupture &&
                    s1.data()->column_built == s2.data()->column_built;
  const bool round_trip = back && back->serialize() == blob;
  const AccuracyReport acc = measure_accuracy(s2, points, seed, 2);
  double chk = 0, ns_cpu = 0;
  const double ns = lookup_median_ns(s2, seed, &chk, &ns_cpu);
  double chk_force = 0, ns_force_cpu = 0;
  const double ns_force = lookup_median_ns(s2, seed, &chk_force, &ns_force_cpu, true);
  const BuildStats& st = s2.stats();

  // 2. Blanket (the paper's box: r in [1, Dmax/Dmin], u* from 0 to u*max) for the same theta and
  // Dmax/Dmin, refined to the same target.
  TableSpec blanket = scene;
  blanket.blanket = true;
  t0 = now_s();
  const BridgeTable bl = must_build(blanket, 2);
  const double build_bl = now_s() - t0;
  const AccuracyReport acc_bl = measure_accuracy(bl, points, seed, 2);

  std::printf("tables_bench: paper scene theta=20 deg, R in [0.0145, 0.0435] mm, u_c=20 kPa, gamma=0.073 N/m\n");
  std::printf("%-44s %s\n", "scene build, 1 thread [s]", fmt("%.3f", build1).c_str());
  std::printf("%-44s %s\n", "scene build, 2 threads [s]", fmt("%.3f", build2).c_str());
  std::printf("%-44s %s\n", "same node data for 1 and 2 threads", same ? "yes" : "NO");
  std::printf("%-44s %d x %d x %d grid, %zu columns, %zu nodes\n", "scene table", st.nr, st.nu, st.ns,
              st.columns, st.nodes);
  std::printf("%-44s %zu bytes (load %.4f s, round trip %s)\n", "scene blob", blob.size(), load_s,
              round_trip ? "bit-identical" : "DIFFERS");
  std::printf("%-44s %.3g (%d centre points)\n", "scene validation max rel err (build)", st.max_rel_err, st.validation_points);
  std::printf("%-44s %d used, %d skipped\n", "random points vs at_distance", acc.points, acc.skipped);
  std::printf("%-44s max %.3g  p99 %.3g\n", "  F* rel err", acc.max_rel_err_f, acc.p99_rel_err_f);
  std::printf("%-44s max %.3g  p99 %.3g\n", "  V* rel err", acc.max_rel_err_v, acc.p99_rel_err_v);
  std::printf("%-44s max %.3g\n", "  delta1, delta2, S*, pi_rr, pi_zz rel err", acc.max_rel_err_other);
  std::printf("%-44s max %.3g\n", "  d*_rupt rel err", acc.max_rel_err_rupture);
  std::printf("%-44s min V* %.3g, min F* %.3g; abs err max V* %.3g, F* %.3g\n", "  near-zero values",
              acc.min_vstar, acc.min_fstar, acc.max_abs_err_v, acc.max_abs_err_f);
  std::printf("%-44s %d points with V* < %.0e, max abs err %.3g\n", "  tiny V*", acc.small_v_points,
              acc.small_v, acc.max_abs_err_small_v);
  const char* kernel = pendular::tables::detail::lookup_uses_avx2() ? "avx2+fma" : "portable (sse2)";
  std::printf("%-44s %s\n", "lookup kernel (chosen at run time)", kernel);
  std::printf("%-44s %.1f ns wall, %.1f ns thread CPU time (checksum %.6g)\n",
              "lookup median, 1 thread, random points", ns, ns_cpu, chk);
  std::printf("%-44s %.1f ns wall, %.1f ns thread CPU time (checksum %.6g)\n",
              "lookup_force (F* only) median, 1 thread", ns_force, ns_force_cpu, chk_force);
  std::printf("%-44s %.3f s, u* in [0, %.6g], %zu nodes, %zu bytes\n", "blanket build, 2 threads", build_bl,
              bl.ustar_max(), bl.nodes(), bl.serialize().size());
  std::printf("%-44s F* max %.3g p99 %.3g; V* max %.3g p99 %.3g (%d used, %d skipped; min V* %.3g, %d with V* < 1e-6, max abs err %.3g)\n",
              "blanket random points", acc_bl.max_rel_err_f, acc_bl.p99_rel_err_f,
              acc_bl.max_rel_err_v, acc_bl.p99_rel_err_v, acc_bl.points, acc_bl.skipped,
              acc_bl.min_vstar, acc_bl.small_v_points, acc_bl.max_abs_err_small_v);
  if (json) {
    std::printf("{\"bench\":\"tables_scene\",\"build_s_1thread\":%.4f,\"build_s_2threads\":%.4f,\"same_nodes\":%s,"
                "\"nr\":%d,\"nu\":%d,\"ns\":%d,\"columns\":%zu,\"nodes\":%zu,\"blob_bytes\":%zu,"
                "\"validation_max_rel_err\":%.4g,\"points\":%d,\"skipped\":%d,"
                "\"max_rel_err_f\":%.4g,\"p99_rel_err_f\":%.4g,\"max_rel_err_v\":%.4g,\"p99_rel_err_v\":%.4g,"
                "\"max_rel_err_other\":%.4g,\"max_rel_err_rupture\":%.4g,\"min_vstar\":%.4g,\"min_fstar\":%.4g,"
                "\"max_abs_err_v\":%.4g,\"max_abs_err_f\":%.4g,\"small_v_points\":%d,\"max_abs_err_small_v\":%.4g,"
                "\"lookup_kernel\":\"%s\",\"lookup_median_ns\":%.2f,\"lookup_median_cpu_ns\":%.2f,"
                "\"lookup_force_median_ns\":%.2f,\"lookup_force_median_cpu_ns\":%.2f}\n",
                build1, build2, same ? "true" : "false", st.nr, st.nu, st.ns, st.columns, st.nodes,
                blob.size(), st.max_rel_err, acc.points, acc.skipped, acc.max_rel_err_f,
                acc.p99_rel_err_f, acc.max_rel_err_v, acc.p99_rel_err_v, acc.max_rel_err_other,
                acc.max_rel_err_rupture, acc.min_vstar, acc.min_fstar, acc.max_abs_err_v,
                acc.max_abs_err_f, acc.small_v_points, acc.max_abs_err_small_v,
                pendular::tables::detail::lookup_uses_avx2() ? "avx2+fma" : "portable", ns, ns_cpu,
                ns_force, ns_force_cpu);
    std::printf("{\"bench\":\"tables_blanket\",\"build_s_2threads\":%.4f,\"ustar_max\":%.6g,\"nodes\":%zu,"
                "\"blob_bytes\":%zu,\"max_rel_err_f\":%.4g,\"p99_rel_err_f\":%.4g,\"max_rel_err_v\":%.4g,"
                "\"p99_rel_err_v\":%.4g,\"points\":%d,\"skipped\":%d,\"min_vstar\":%.4g,\"small_v_points\":%d,"
                "\"max_abs_err_small_v\":%.4g}\n",
                build_bl, bl.ustar_max(), bl.nodes(), bl.serialize().size(), acc_bl.max_rel_err_f,
                acc_bl.p99_rel_err_f, acc_bl.max_rel_err_v, acc_bl.p99_rel_err_v, acc_bl.points,
                acc_bl.skipped, acc_bl.min_vstar, acc_bl.small_v_points, acc_bl.max_abs_err_small_v);
  }

  // 3. Error against table size and build time, for several targets.
  std::printf("\n%-8s %9s %7s %9s %8s %9s %9s %9s %9s %9s %8s\n", "target", "grid", "nodes",
              "blob[B]", "build[s]", "valid.err", "F max", "F p99", "V max", "V p99", "look[ns]");
  for (double target : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    t0 = now_s();
    const BridgeTable t = must_build(paper_scene(target), 2);
    const double b = now_s() - t0;
    const AccuracyReport a = measure_accuracy(t, points, seed + 1, 2);
    const BuildStats& s = t.stats();
    double c = 0, lcpu = 0;
    lookup_median_ns(t, seed, &c, &lcpu);
    char grid[32];
    std::snprintf(grid, sizeof grid, "%dx%dx%d", s.nr, s.nu, s.ns);
    std::printf("%-8.0e %9s %7zu %9zu %8.3f %9.3g %9.3g %9.3g %9.3g %9.3g %8.1f\n", target, grid,
                s.nodes, t.serialize().size(), b, s.max_rel_err, a.max_rel_err_f, a.p99_rel_err_f,
                a.max_rel_err_v, a.p99_rel_err_v, lcpu);
    if (json)
      std::printf("{\"bench\":\"tables_target\",\"target\":%.0e,\"nr\":%d,\"nu\":%d,\"ns\":%d,\"nodes\":%zu,"
                  "\"blob_bytes\":%zu,\"build_s\":%.4f,\"validation_max_rel_err\":%.4g,\"max_rel_err_f\":%.4g,"
                  "\"p99_rel_err_f\":%.4g,\"max_rel_err_v\":%.4g,\"p99_rel_err_v\":%.4g,\"lookup_median_cpu_ns\":%.2f}\n",
                  target, s.nr, s.nu, s.ns, s.nodes, t.serialize().size(), b, s.max_rel_err,
                  a.max_rel_err_f, a.p99_rel_err_f, a.max_rel_err_v, a.p99_rel_err_v, lcpu);
  }
  std::printf("(look[ns]: median single-thread lookup, thread CPU time, random in-domain points)\n");
  return 0;
}
