#include "tables/column.h"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "bridge/branch.h"
#include "bridge/solve.h"

namespace pendular::tables::detail {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Branch {
  double r, theta, ustar;
  long long* solves;
  bridge::BridgeState at(double d1) const {
    ++*solves;
    return bridge::solve_rad(r, theta, ustar, d1);
  }
};

NodeValues values_of(const bridge::BridgeState& b) {
  NodeValues v{};
  v[kLogF] = std::log(b.fstar);
  v[kLogV] = std::log(b.vstar);
  v[kDelta1] = b.delta1_rad;
  v[kDelta2] = b.delta2_rad;
  v[kPiRR] = b.pi_rr;
  v[kPiZZ] = b.pi_zz;
  return v;
}

// Root of f on [a, b] with f(a) <= 0 <= f(b) (or the reverse), TOMS 748, bounded iterations.
template <class F>
double root(F f, double a, double b, double fa, double fb) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  std::uintmax_t iters = 100;
  const auto res = boost::math::tools::toms748_solve(
      f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(46), iters);
  return 0.5 * (res.first + res.second);
}

// delta1 of the contact bridge (d* = 0) on the stable branch [delta1_rupt, 90 - theta], or a
// negative value if the branch does not reach contact.
double contact_delta1(const Branch& br, double d1_rupt, double dstar_rupt) {
  const double top = std::numbers::pi / 2 - br.theta;
  const bridge::BridgeState bt = br.at(top);
  if (!bt.ok()) return -1;
  if (bt.dstar > 0) return -1;
  auto f = [&](double d1) {
    const bridge::BridgeState b = br.at(d1);
    return b.ok() ? b.dstar : -1.0;  // a failed solve never happens on valid input; treat as past
  };
  return root(f, d1_rupt, top, dstar_rupt, bt.dstar);
}

}  // namespace

Column compute_column(double r, double theta_rad, double ustar, const std::vector<double>& s,
                      bool allow_partial) {
  Column col;
  const Branch br{r, theta_rad, ustar, &col.solves};
  const bridge::RuptureResult rup = bridge::rupture(r, theta_rad * kRadToDeg, ustar);
  col.solves += 150;  // rupture()'s documented cost; it does not report its count
  if (rup.status != bridge::Status::ok || !(rup.dstar_rupture > 0)) {
    col.error = "no rupture found at r = " + std::to_string(r) + ", u* = " + std::to_string(ustar) +
                ": " + rup.message;
    return col;
  }
  col.dstar_rupture = rup.dstar_rupture;
  col.delta1_rupture_rad = rup.delta1_rupture_rad;
  double d1c = contact_delta1(br, rup.delta1_rupture_rad, rup.dstar_rupture);
  double s_end = 1.0;  // s at the branch's end (1 at contact)
  if (!(d1c > 0)) {
    const bridge::BridgeState end = br.at(std::numbers::pi / 2 - theta_rad);
    if (!allow_partial || !end.ok() || !(end.dstar > 0) || !(end.vstar > 0)) {
      col.error = "the stable branch does not reach contact at r = " + std::to_string(r) +
                  ", u* = " + std::to_string(ustar) + " (it ends at delta1 = 90 - theta)";
      return col;
    }
    d1c = std::numbers::pi / 2 - theta_rad;
    col.dstar_min = end.dstar;
    s_end = std::sqrt(std::max(0.0, 1.0 - end.dstar / rup.dstar_rupture));
  }
  col.delta1_contact_rad = d1c;
  col.present.assign(s.size(), 1);
  // s(delta1) is analytic and increasing on [delta1_rupt, delta1_contact]: nearly linear, so
  // TOMS 748 converges in a few solves. Brackets shrink as s ascends.
  const double dr = rup.dstar_rupture;
  auto s_of = [&](const bridge::BridgeState& b) {
    return std::sqrt(std::max(0.0, 1.0 - b.dstar / dr));
  };
  col.values.resize(s.size());
  std::vector<std::size_t> order(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
  double lo = rup.delta1_rupture_rad;
  for (std::size_t idx : order) {
    const double sk = s[idx];
    if (sk > s_end) {
      col.present[idx] = 0;
      continue;
    }
    bridge::BridgeState b;
    if (sk <= 0) {
      b = rup.bridge;
    } else {
      double d1;
      if (sk >= s_end) {
        d1 = d1c;
      } else {
        auto f = [&](double x) {
          const bridge::BridgeState bx = br.at(x);
          return (bx.ok() ? s_of(bx) : 1.0) - sk;
        };
        d1 = root(f, lo, d1c, -sk, s_end - sk);
      }
      b = br.at(d1);
      lo = d1;
    }
    if (!b.ok() || !(b.vstar > 0) || !(b.fstar > 0)) {
      col.error = "solver failed on the stable branch at r = " + std::to_string(r) +
                  ", u* = " + std::to_string(ustar) + ", s = " + std::to_string(sk);
      return col;
    }
    col.values[idx] = values_of(b);
  }
  col.ok = true;
  return col;
}

double contact_mean_filling_angle(double r, double theta_rad, double ustar) {
  long long solves = 0;
  const Branch br{r, theta_rad, ustar, &solves};
  const bridge::RuptureResult rup = bridge::rupture(r, theta_rad * kRadToDeg, ustar);
  if (rup.status != bridge::Status::ok) return -1;
  const double d1c = contact_delta1(br, rup.delta1_rupture_rad, rup.dstar_rupture);
  if (!(d1c > 0)) return -1;
  const bridge::BridgeState b = br.at(d1c);
  if (!b.ok()) return -1;
  return 0.5 * (b.delta1_rad + b.delta2_rad);
}

}  // namespace pendular::tables::detail
