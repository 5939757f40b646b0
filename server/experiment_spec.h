// Experiment specs at the service boundary: defaults, validation against
// each field's range, and translation to core/experiments specs. Pure
// functions; the worker and the submit path share them.
#pragma once

#include <optional>
#include <string>

#include "experiments/isotropic.h"
#include "experiments/swcc.h"
#include "experiments/triaxial.h"
#include "pendular/v1/experiments.pb.h"

namespace pendular::server {

// Resource limits of this daemon (flags). Exceeding one is RESOURCE_EXHAUSTED.
struct ExperimentLimits {
  int max_particles = 20000;
  int max_queued_jobs = 1000;
  int max_series_rows = 100000;  // rows a job may record
};

struct SpecError {
  bool resource = false;  // a limit (RESOURCE_EXHAUSTED) rather than a bad value (INVALID_ARGUMENT)
  std::string field;
  std::string message;
};

// Fills unset fields with their defaults (the paper's Table 1 and the protocol defaults).
pendular::v1::ExperimentSpec with_defaults(pendular::v1::ExperimentSpec spec);
// Checks every field of a defaulted spec; the first failure names the field and its range.
std::optional<SpecError> validate(const pendular::v1::ExperimentSpec& spec, const ExperimentLimits& limits);
// isotropic, triaxial or swcc.
std::string kind_of(const pendular::v1::ExperimentSpec& spec);

experiments::IsotropicSpec to_isotropic(const pendular::v1::ExperimentSpec& spec);
experiments::TriaxialSpec to_triaxial(const pendular::v1::ExperimentSpec& spec);
// Suction path: the dry preparation (scene, material, preparation tolerances), the liquid
// (fluid.theta_deg, gamma, menisci; fluid.suction_pa unused) and swcc.suctions_pa at swcc.pressure_pa.
experiments::SwccSpec to_swcc(const pendular::v1::ExperimentSpec& spec);

}  // namespace pendular::server
