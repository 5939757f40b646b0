// Test bounds from the solvers' accuracy contract (core/bridge/accuracy.h): a computed bridge
// agrees with a reference when every output differs by no more than kContractMargin times the
// sum of both stated bounds (the reference's own error counts too). The margin covers what the
// contract benchmark cannot sample: another CPU's libm, another compiler's rounding.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../../common/platform.h"
#include "bridge/accuracy.h"
#include "bridge/state.h"

namespace pendular::bridge::testing {

inline constexpr double kContractMargin = 2.0;

// reference_options: how `reference` was computed; nullptr for an exact reference (the catenoid).
inline ::testing::AssertionResult within_contract(const BridgeState& computed, const SolveOptions& options,
                                                  const BridgeState& reference,
                                                  const SolveOptions* reference_options) {
  std::string bad;
  for (Output o : all_outputs()) {
    const double err = std::abs(value(computed, o) - value(reference, o));
    double bound = error_bound(computed, options, o);
    if (reference_options != nullptr) bound += error_bound(reference, *reference_options, o);
    bound *= kContractMargin;
    if (!(err <= bound)) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "\n  %s: computed %.17g, reference %.17g, |error| %.3g > bound %.3g (%.3g x scale %.3g)",
                    to_string(o), value(computed, o), value(reference, o), err, bound, bound / scale(reference, o),
                    scale(reference, o));
      bad += buf;
    }
  }
  if (bad.empty()) return ::testing::AssertionSuccess();
  char head[200];
  std::snprintf(head, sizeof head, "bridge r=%.17g theta=%.17g rad u*=%.17g delta1=%.17g rad outside its contract:",
                computed.r, computed.theta_rad, computed.ustar, computed.delta1_rad);
  return ::testing::AssertionFailure() << head << bad << "\n  " << pendular::testing::platform();
}

}  // namespace pendular::bridge::testing
