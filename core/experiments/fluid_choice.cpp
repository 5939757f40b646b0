#include "experiments/fluid_choice.h"

#include <cstdio>

namespace pendular::experiments {

MeniscusChoice choose_meniscus_mode(const FluidRequest& r, const FluidFieldNames& names) {
  MeniscusChoice out;
  const bool liquid = r.suction_pa != 0 || r.theta_deg.has_value();
  if (!r.menisci) {
    out.mode = liquid ? capillary::kDefaultMeniscusMode : capillary::MeniscusMode::dry;
    return out;
  }
  out.mode = *r.menisci;
  if (out.mode != capillary::MeniscusMode::dry || !liquid) return out;
  char given[160];
  if (r.suction_pa != 0)
    std::snprintf(given, sizeof given, "%s %.10g Pa", names.suction.c_str(), r.suction_pa);
  else
    std::snprintf(given, sizeof given, "%s %.10g deg", names.theta.c_str(), *r.theta_deg);
  FieldError e;
  e.field = names.menisci;
  e.range = "{contacts_only, contacts_then_stretched, all_admissible} or unset (default contacts_then_stretched) when " +
            names.suction + " or " + names.theta + " is given";
  e.got = "dry";
  e.why = std::string("dry with ") + given + ": a dry run would ignore the liquid; drop " + names.menisci +
          " dry, or drop " + (r.suction_pa != 0 ? names.suction : names.theta) + " for a dry test";
  out.error = renamed(e, e.field);  // builds the message
  return out;
}

}  // namespace pendular::experiments
