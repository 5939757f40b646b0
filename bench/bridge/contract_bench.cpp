// contract_bench: measures the bridge solvers' errors against the accuracy contract (accuracy.h)
// over random bridges spread over the whole validated domain, and prints, per comparison, domain
// and output, the largest error seen as a fraction of the output's scale and of its stated bound.
//
// Samples (deterministic, --seed): r log-uniform in [1, 1000] (a quarter at r = 1), theta uniform in
// [0, 89.9] deg (a fifth at 0), delta1 = f (90 - theta) with f log-uniform in [1e-9, 1] (a seventh
// within 1e-3 of the top), u* = 0 for half of them, else log-uniform in [1e-6, 1e6].
// Truths: u* = 0, the exact catenoid (catenoid.h) in 50-digit arithmetic; u* > 0, the arc-length
// solver at rel_tol 1e-15 (the bound then is fast's plus arclength's, as the tests use it).
//
// Usage: contract_bench [--samples N] [--seed S]
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bridge/accuracy.h"
#include "bridge/bridge.h"
#include "bridge/catenoid.h"

using namespace pendular::bridge;
using Q = boost::multiprecision::cpp_bin_float_50;

namespace {

struct Worst {
  double scaled = 0;  // |error| / scale
  double ratio = 0;   // |error| / bound
  std::string where;
};

constexpr int kOutputs = 14;
// [comparison][domain][output]
Worst table[3][2][kOutputs];
int counts[3][2] = {};

void record(int cmp, int dom, const BridgeState& a, const BridgeState& truth, double bound_extra_factor,
            const SolveOptions& oa, const SolveOptions* ot) {
  ++counts[cmp][dom];
  int k = 0;
  for (Output o : all_outputs()) {
    const double err = std::abs(value(a, o) - value(truth, o));
    double bound = error_bound(a, oa, o) * bound_extra_factor;
    if (ot != nullptr) bound += error_bound(truth, *ot, o);
    const double sc = scale(truth, o);
    Worst& w = table[cmp][dom][k++];
    const double scaled = sc > 0 ? err / sc : (err > 0 ? INFINITY : 0);
    const double ratio = bound > 0 ? err / bound : (err > 0 ? INFINITY : 0);
    if (ratio > w.ratio || (w.where.empty() && ratio >= w.ratio)) {
      w.ratio = ratio;
      char buf[160];
      std::snprintf(buf, sizeof buf, "r=%.6g th=%.6g u=%.4g d1=%.4g", a.r, a.theta_rad * 180 / M_PI, a.ustar,
                    a.delta1_deg());
      w.where = buf;
    }
    w.scaled = std::max(w.scaled, scaled);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 4000;
  unsigned long long seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--samples") && i + 1 < argc) {
      samples = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: contract_bench [--samples N] [--seed S]\n");
      return 2;
    }
  }
  if (samples < 1 || samples > 10000000) {
    std::fprintf(stderr, "contract_bench: --samples must be in [1, 10000000]\n");
    return 2;
  }
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  SolveOptions fast;
  SolveOptions arc;
  arc.method = Method::arclength;
  arc.rel_tol = 1e-15;
  int failed = 0;
  for (int k = 0; k < samples; ++k) {
    const double r = k % 4 == 0 ? 1.0 : std::exp(u01(g) * std::log(1000.0));
    const double th = k % 5 == 0 ? 0.0 : u01(g) * 89.9;
    const double f = k % 7 == 0 ? 1 - 1e-3 * u01(g) : std::exp(std::log(1e-9) * u01(g));
    const double d1 = f * (90 - th);
    const bool zero = k % 2 == 0;
    const double u = zero ? 0.0 : std::exp(std::log(1e-6) + u01(g) * std::log(1e12));
    const int dom = in_core_domain(r, u) ? 0 : 1;
    const BridgeState s = solve(r, th, u, d1, fast);
    const BridgeState a = solve(r, th, u, d1, arc);
    if (!s.ok() || !a.ok()) {
      ++failed;
      std::printf("not ok: r=%g th=%g u=%g d1=%g: %s / %s\n", r, th, u, d1, s.message.c_str(), a.message.c_str());
      continue;
    }
    if (zero) {
      const BridgeState e = catenoid_state<Q>(s.r, s.theta_rad, s.delta1_rad, boost::math::constants::pi<Q>());
      record(0, dom, s, e, 1.0, fast, nullptr);
      record(1, dom, a, e, 1.0, arc, nullptr);
    } else {
      record(2, dom, s, a, 1.0, fast, &arc);
    }
  }
  const char* cmp_name[3] = {"fast vs exact (u*=0)", "arclength vs exact (u*=0)", "fast vs arclength (u*>0)"};
  const char* dom_name[2] = {"core (r<=20, u*<=2e4)", "extended (r<=1000, u*<=1e6)"};
  std::printf("contract_bench: %d samples, seed %llu; error/scale = largest |error| / scale(output); "
              "error/bound = largest |error| / stated bound (<= 0.1 means the contract has 10x margin)\n",
              samples, seed);
  double worst_ratio = 0;
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 2; ++d) {
      std::printf("\n%s, %s: %d bridges\n", cmp_name[c], dom_name[d], counts[c][d]);
      std::printf("  %-16s %12s %12s  %s\n", "output", "error/scale", "error/bound", "worst bound ratio at");
      int k = 0;
      for (Output o : all_outputs()) {
        const Worst& w = table[c][d][k++];
        std::printf("  %-16s %12.3g %12.3g  %s\n", to_string(o), w.scaled, w.ratio, w.where.c_str());
        worst_ratio = std::max(worst_ratio, w.ratio);
      }
    }
  std::printf("\nlargest error/bound over everything: %.3g; solves not ok: %d\n", worst_ratio, failed);
  return 0;
}
