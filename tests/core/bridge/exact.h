// The exact zero-suction bridge (core/bridge/catenoid.h) in 50-digit arithmetic, as a BridgeState
// with every output the accuracy contract covers: the reference where the arc-length solver is
// itself inexact (a nearly vertical start, delta1 + theta -> 0).
#pragma once

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "bridge/catenoid.h"
#include "bridge/state.h"

namespace pendular::bridge::testing {

inline BridgeState exact_catenoid(double r, double theta_rad, double delta1_rad) {
  using Q = boost::multiprecision::cpp_bin_float_50;
  return catenoid_state<Q>(r, theta_rad, delta1_rad, boost::math::constants::pi<Q>());
}

}  // namespace pendular::bridge::testing
