// Which meniscus mode a request runs with, decided here once for every adapter (the daemon's
// specs, pendular-run's flags), so that the CLI, the daemon and pendular-run agree.
//
// A request that gives a suction or a contact angle asks for a wet test: without a named mode it
// gets the paper's contacts_then_stretched (capillary::kDefaultMeniscusMode; the paper's Section 4
// model). Neither given and no mode named: dry. `dry` named together with a suction or an angle is
// refused, naming both fields: it would run dry what was asked wet, and label a dry result with a
// theta and a u_c it never had.
#pragma once

#include <optional>
#include <string>

#include "capillary/meniscus_mode.h"
#include "experiments/validate.h"

namespace pendular::experiments {

// What the request gave, before any default. A suction of 0 is "no suction".
struct FluidRequest {
  std::optional<capillary::MeniscusMode> menisci;  // nullopt: no mode named
  double suction_pa = 0;
  std::optional<double> theta_deg;                 // nullopt: no angle given
};

// The adapter's names of the three inputs, for the error message.
struct FluidFieldNames {
  std::string menisci = "fluid.menisci";
  std::string suction = "fluid.suction_pa";
  std::string theta = "fluid.contact_angle_deg";
};

// The mode the request runs with; an error (field: names.menisci) for dry with a suction or angle.
struct MeniscusChoice {
  capillary::MeniscusMode mode = capillary::MeniscusMode::dry;
  std::optional<FieldError> error;
};
MeniscusChoice choose_meniscus_mode(const FluidRequest& request, const FluidFieldNames& names = {});

}  // namespace pendular::experiments
