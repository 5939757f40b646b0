// wet_bench [--steps K] [--warmup K] [--repeats R] [--suction PA] [--theta DEG] [--threads T] [--modes M,...]
//           PACKING...
// Step cost of the wet kernel against the dry kernel on the same packing and the same law (the
// paper's: kn = 2Y R1R2/(R1+R2), ks = P kn, Coulomb, local damping 0.2; dt and skin as the peer
// bench, 3e-8 s and 8.7 um). For each packing a scene bridge table is built once for the fluid
// (theta, suction, gamma = 0.073 N/m, relative accuracy 1e-4) over the packing's radii; then, per
// round, a fresh scene per variant — dry, contacts_then_stretched (the default mode),
// contacts_only, all_admissible — runs the warm-up and K timed steps. Rounds are interleaved
// (one run of every variant per round) so that load changes on a shared machine hit all alike.
// --modes keeps only the listed wet modes (the dry reference always runs). Prints best and median M particle-steps/s (wall clock), the median ratio of wet to dry step time
// (per round, dry of the same round), menisci, contacts and list pairs per particle after the run.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dem/measurements.h"
#include "dem/packing_io.h"
#include "dem/scene.h"
#include "experiments/material.h"
#include "capillary/meniscus_mode.h"

namespace dem = pendular::dem;
namespace ex = pendular::experiments;
namespace capillary = pendular::capillary;
namespace tables = pendular::tables;

namespace {

struct Variant {
  const char* name;
  bool wet;
  capillary::MeniscusMode mode;
};

struct RunResult {
  double wall_s = 0, cpu_s = 0;
  double menisci_per_particle = 0, contacts_per_particle = 0, pairs_per_particle = 0;
  long long rebuilds = 0;
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec);
}

double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return l;
}

RunResult run_one(const dem::Packing& pk, const Variant& v, const std::shared_ptr<const tables::BridgeTable>& table, const ex::FluidSpec& fluid,
                  std::int64_t warmup, std::int64_t steps, int threads) {
  dem::SceneSettings set;
  set.law = dem::ContactLaw::linear;
  set.threads = threads;
  set.timestep_s = 3e-8;
  set.neighbor.skin_m = 8.7e-6;
  set.local_damping = 0.2;
  if (v.wet) {
    ex::FluidSpec f = fluid;
    f.menisci = v.mode;
    set.capillary = ex::capillary_params(f, table);
  }
  dem::Scene scene(pk.particles, pk.cell, set);
  scene.run(warmup);
  const long long r0 = scene.pair_list().rebuild_count;
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  scene.run(steps);
  RunResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = cpu_seconds() - c0;
  r.rebuilds = scene.pair_list().rebuild_count - r0;
  scene.step(true);  // untimed measuring step: contacts and menisci
  const double n = static_cast<double>(scene.particles().size());
  r.contacts_per_particle = dem::coordination_number(scene);
  r.menisci_per_particle = static_cast<double>(scene.last_measure().menisci) / n;
  r.pairs_per_particle = static_cast<double>(scene.pair_list().pairs.size()) / n;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[(v.size() - 1) / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t steps = 2000, warmup = 200;
  int repeats = 3, threads = 1;
  double suction_pa = 20e3, theta_deg = 0;
  std::vector<std::string> files;
  std::string modes = "contacts_then_stretched,contacts_only,all_admissible";
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    const bool more = a + 1 < argc;
    if (s == "--steps" && more) {
      steps = std::atoll(argv[++a]);
    } else if (s == "--warmup" && more) {
      warmup = std::atoll(argv[++a]);
    } else if (s == "--repeats" && more) {
      repeats = std::atoi(argv[++a]);
    } else if (s == "--threads" && more) {
      threads = std::atoi(argv[++a]);
    } else if (s == "--suction" && more) {
      suction_pa = std::atof(argv[++a]);
    } else if (s == "--theta" && more) {
      theta_deg = std::atof(argv[++a]);
    } else if (s == "--modes" && more) {
      modes = argv[++a];
    } else if (s == "--help" || s == "-h") {
      std::printf(
          "usage: wet_bench [--steps K] [--warmup K] [--repeats R] [--suction PA] [--theta DEG] [--threads T] "
          "[--modes contacts_then_stretched,contacts_only,all_admissible] PACKING.xyzr...\n");
      return 0;
    } else {
      files.push_back(s);
    }
  }
  if (files.empty() || steps < 1 || warmup < 0 || repeats < 1 || threads < 1 || !(suction_pa > 0)) {
    std::fprintf(stderr, "error: give at least one packing; --steps, --repeats, --threads >= 1, --suction > 0\n");
    return 2;
  }
  ex::FluidSpec fluid;
  fluid.enabled = true;
  fluid.suction_pa = suction_pa;
  fluid.contact_angle_deg = theta_deg;
  std::vector<Variant> variants = {{"dry", false, capillary::MeniscusMode::dry}};
  {
    const Variant wet_variants[] = {
        {"wet contacts_then_stretched", true, capillary::MeniscusMode::contacts_then_stretched},
        {"wet contacts_only", true, capillary::MeniscusMode::contacts_only},
        {"wet all_admissible", true, capillary::MeniscusMode::all_admissible}};
    const std::string list = "," + modes + ",";
    for (const Variant& v : wet_variants) {
      if (list.find(std::string(",") + capillary::to_string(v.mode) + ",") != std::string::npos) variants.push_back(v);
    }
    if (variants.size() == 1) {
      std::fprintf(stderr, "error: --modes: give contacts_then_stretched, contacts_only or all_admissible\n");
      return 2;
    }
  }
  const int kVariants = static_cast<int>(variants.size());
  std::printf("paper's law, dt = 3e-8 s, skin 8.7 um, theta = %g deg, suction = %g Pa, gamma = %g N/m, %d thread(s), "
              "%lld timed steps after %lld warm-up, %d interleaved rounds; load average %.2f at start\n\n",
              theta_deg, suction_pa, fluid.surface_tension_n_per_m, threads, static_cast<long long>(steps),
              static_cast<long long>(warmup), repeats, load_average());
  std::printf("| particles | kernel | best M p-steps/s | median | median wet/dry step time (wall) | (cpu) | "
              "menisci/particle | contacts/particle | pairs/particle | rebuilds |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  for (const auto& file : files) {
    const dem::Packing pk = dem::load_packing(file, 2650.0);
    const auto [lo, hi] = std::minmax_element(pk.particles.radius.begin(), pk.particles.radius.end());
    const auto tb0 = std::chrono::steady_clock::now();
    const std::shared_ptr<const tables::BridgeTable> table = ex::build_fluid_table(fluid, *lo, *hi, 2);
    const double table_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb0).count();
    std::vector<std::vector<RunResult>> res(variants.size());
    for (int r = 0; r < repeats; ++r) {
      for (int k = 0; k < kVariants; ++k) res[k].push_back(run_one(pk, variants[k], table, fluid, warmup, steps, threads));
    }
    const double n = static_cast<double>(pk.particles.size());
    for (int k = 0; k < kVariants; ++k) {
      std::vector<double> rate, ratio_wall, ratio_cpu;
      for (int r = 0; r < repeats; ++r) {
        rate.push_back(n * static_cast<double>(steps) / res[k][r].wall_s / 1e6);
        ratio_wall.push_back(res[k][r].wall_s / res[0][r].wall_s);
        ratio_cpu.push_back(res[k][r].cpu_s / res[0][r].cpu_s);
      }
      const RunResult& last = res[k].back();
      std::printf("| %zu | %s | %.2f | %.2f | %.2f | %.2f | %.3f | %.3f | %.3f | %lld |\n", pk.particles.size(),
                  variants[k].name, *std::max_element(rate.begin(), rate.end()), median(rate), median(ratio_wall),
                  median(ratio_cpu), last.menisci_per_particle, last.contacts_per_particle, last.pairs_per_particle,
                  last.rebuilds);
      std::fflush(stdout);
    }
    std::printf("(table for %s: built in %.1f s; load average %.2f at the end)\n", file.c_str(), table_s, load_average());
  }
  return 0;
}
