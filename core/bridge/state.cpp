#include "bridge/state.h"

#include <numbers>

namespace pendular::bridge {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::invalid_input: return "invalid_input";
    case Status::no_delta2_root: return "no_delta2_root";
    case Status::diverged: return "diverged";
    case Status::step_limit: return "step_limit";
    case Status::not_converged: return "not_converged";
    case Status::no_bridge: return "no_bridge";
  }
  return "unknown";
}

const char* to_string(Method m) noexcept {
  switch (m) {
    case Method::fast: return "fast";
    case Method::reference: return "reference";
    case Method::arclength: return "arclength";
  }
  return "unknown";
}

double BridgeState::delta1_deg() const noexcept { return delta1_rad * 180.0 / std::numbers::pi; }
double BridgeState::delta2_deg() const noexcept { return delta2_rad * 180.0 / std::numbers::pi; }

}  // namespace pendular::bridge
