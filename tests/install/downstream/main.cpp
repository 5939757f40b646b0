// Uses an installed Pendular: the bridge solver, and the experiments library (which pulls in dem,
// wet, tables and io) through its validator.
#include <cstdio>

#include "bridge/solve.h"
#include "experiments/validate.h"

int main() {
  const pendular::bridge::BridgeState b = pendular::bridge::solve(1.0, 20.0, 100.0, 10.0);
  if (b.status != pendular::bridge::Status::ok) {
    std::printf("solve failed: %s\n", b.message.c_str());
    return 1;
  }
  pendular::experiments::TriaxialSpec spec;
  spec.confining_pa = -1;  // invalid on purpose: the validator names the field
  const auto e = pendular::experiments::check(spec);
  std::printf("force %.12g volume %.12g distance %.12g\nvalidator: %s\n", b.fstar, b.vstar, b.dstar,
              e ? e->message.c_str() : "accepted");
  return e && e->field == "triaxial.confining_pa" ? 0 : 1;
}
