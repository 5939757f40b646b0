#include "bridge/arclength.h"

#include <array>
// Odeint's stepper copy constructors copy not-yet-sized scratch arrays, which GCC flags as
// -Wmaybe-uninitialized inside the Boost headers; the scratch is written before it is read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>

#include "bridge/detail.h"

namespace pendular::bridge {
namespace {

using T = long double;
using State = std::array<T, 7>;  // z, rho, psi, V, S, pi_rr, pi_zz

struct Rhs {
  T ustar;
  void operator()(const State& y, State& dy, T /*s*/) const {
    const T c = std::cos(y[2]), s = std::sin(y[2]), rho = y[1];
    const T pi = std::numbers::pi_v<T>;
    dy[0] = c;
    dy[1] = s;
    dy[2] = ustar + c / rho;
    dy[3] = pi * rho * rho * c;
    dy[4] = 2 * pi * rho;
    dy[5] = pi * rho * c * c;
    dy[6] = 2 * pi * rho * s * s;
  }
};

}  // namespace

BridgeState solve_arclength(double r_in, double theta_in, double ustar_in, double d1_in,
                            double rel_tol, long long max_steps) {
  namespace odeint = boost::numeric::odeint;
  using Stepper = odeint::runge_kutta_fehlberg78<State, T, State, T>;
  using Checker = odeint::default_error_checker<T, typename Stepper::algebra_type,
                                                typename Stepper::operations_type>;
  using Controlled = odeint::controlled_runge_kutta<Stepper, Checker>;

  BridgeState b;
  const T r = r_in, theta = theta_in, ustar = ustar_in, d1 = d1_in;
  const T pi = std::numbers::pi_v<T>;
  if (max_steps <= 0) max_steps = 200000;
  State y{0, std::sin(d1) / r, d1 + theta - pi / 2, 0, 0, 0, 0};
  const T rho0 = y[1];
  // Pure relative control (abs 1e-40) with the dt*|dy/dt| term so components starting at 0 are fine.
  Controlled ctrl(Checker(T(1e-40) * rho0, T(rel_tol), T(1), T(1)));
  Stepper single;
  const Rhs rhs{ustar};
  // At the contact with the large sphere: rho = sin(delta2), psi = 90deg - delta2 - theta, i.e.
  // rho = cos(theta + psi). Only psi >= 0 is admissible (see delta2.h for why).
  auto reached = [&](const State& s) { return s[2] >= 0 && s[1] - std::cos(theta + s[2]) >= 0; };
  T s = 0, ds = rho0 * T(1e-3);
  long long steps = 0;
  T neck = y[2] >= 0 ? rho0 : rho0;  // refined below where psi crosses 0
  if (reached(y)) {  // zero-length meniscus (r = 1, delta1 = 90 - theta)
  } else {
    for (;;) {
      if (++steps > max_steps) {
        b.status = Status::step_limit;
        b.message = "arclength: step limit reached before the large sphere";
        b.work = steps;
        return b;
      }
      State prev = y;
      const T s_prev = s;
      T ds_try = ds;
      odeint::controlled_step_result res = odeint::fail;
      for (int k = 0; k < 200 && res == odeint::fail; ++k) res = ctrl.try_step(rhs, y, s, ds_try);
      if (res == odeint::fail || !(y[1] > 0) || !std::isfinite(static_cast<double>(y[1]))) {
        b.status = Status::diverged;
        b.message = "arclength: integration failed";
        b.work = steps;
        return b;
      }
      ds = ds_try;
      if (prev[2] < 0 && y[2] >= 0) {  // the neck (psi = 0) lies in this step
        T lo = 0, hi = s - s_prev;
        State yt{};
        for (int k = 0; k < 80; ++k) {
          const T mid = (lo + hi) / 2;
          yt = prev;
          single.do_step(rhs, yt, s_prev, mid);
          if (yt[2] >= 0) hi = mid; else lo = mid;
        }
        neck = yt[1];
      }
      if (reached(y)) {
        // Bisection on the step length from `prev`: reached() is monotone along the step
        // (psi increases; once psi >= 0, rho - cos(theta + psi) increases).
        T lo = 0, hi = s - s_prev;
        State yt{};
        for (int k = 0; k < 80; ++k) {
          const T mid = (lo + hi) / 2;
          yt = prev;
          single.do_step(rhs, yt, s_prev, mid);
          if (reached(yt)) hi = mid; else lo = mid;
        }
        y = prev;
        single.do_step(rhs, y, s_prev, hi);
        break;
      }
    }
  }
  const T d2 = pi / 2 - theta - y[2];
  const T c = std::sin(d1) / r * std::sin(d1 + theta) + ustar / 2 * std::sin(d1) * std::sin(d1) / (r * r);
  // Neck radius: the ODE's own rho where psi = 0 (located by bisection), not Eq. (6), so that the
  // neck-radius formula can be tested against it.
  detail::fill_state<T>(b, r, theta, ustar, d1, d2, c, y[0], y[3], y[4], y[5], y[6], neck);
  b.work = steps;
  return b;
}

}  // namespace pendular::bridge

#pragma GCC diagnostic pop
