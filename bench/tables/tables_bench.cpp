// tables_bench: build time, size, accuracy and lookup speed of scene bridge tables.
//
//   tables_bench [--json] [--points N] [--seed S]
//
// Scene: the paper's (theta = 20 deg, Rmin = 0.0145 mm, Rmax = 0.0435 mm, u_c = 20 kPa,
// gamma = 0.073 N/m). Every number printed is measured in this run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "tables/table.h"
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

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int points = 10000;
  std::uint64_t seed = 20261212;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--points") && i + 1 < argc) points = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: tables_bench [--json] [--points N] [--seed S]\n");
      return 2;
    }
  }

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

  // 2. Blanket (the paper's data set layout) for the same theta and Dmax/Dmin.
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
