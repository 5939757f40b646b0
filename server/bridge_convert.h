// Conversions between bridge messages and core/bridge values, shared by the
// bridge and table services. Pure functions of their inputs.
#pragma once

#include <optional>
#include <string>

#include "bridge/state.h"
#include "pendular/v1/bridge.pb.h"

namespace pendular::server {

inline constexpr double kDefaultGammaNPerM = 0.073;

// The pair and suction resolved to the paper's dimensionless variables.
struct Resolved {
  double r = 1, theta_deg = 0, ustar = 0;
  bool dimensional = false;
  double r2_m = 0, gamma_n_per_m = 0, suction_pa = 0;  // set when dimensional
};

// Resolves conditions, or returns the error naming the offending field.
// `prefix` is the field path of `c` in the request, e.g. "conditions".
std::optional<bridge::InputError> resolve(const pendular::v1::BridgeConditions& c, const std::string& prefix,
                                          Resolved& out);

// Fills the printable bridge from a core state; adds SI values when dimensional.
void to_proto(const bridge::BridgeState& s, const Resolved& res, const std::string& method,
              pendular::v1::Bridge* out);
void to_proto(const bridge::BridgeState& s, pendular::v1::BridgeGeometry* out);

}  // namespace pendular::server
