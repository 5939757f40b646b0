// Experiment specs at the service boundary: defaults, translation to core/experiments specs, and
// validation. Every domain is core's (experiments/validate.h): validate() translates the spec and
// asks core, then names the failing field by its path in the spec's JSON mapping. Only this
// daemon's resource limits (policy, not domain) and the shape of the message (a known meniscus
// mode name, one protocol) are checked here. Pure functions; the worker and the submit path share
// them.
#pragma once

#include <cstdint>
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
  int max_threads = 64;          // OpenMP threads one job may take
  std::int64_t max_packing_bytes = std::int64_t{8} << 20;  // scene.packing.content (--max-packing-mb)
  int max_vtk_records = 1000;                              // VTK records per job (--max-vtk-records)
  std::int64_t max_vtk_bytes = std::int64_t{2048} << 20;   // VTK bytes per job (--max-vtk-mb)
};

struct SpecError {
  bool resource = false;  // a limit (RESOURCE_EXHAUSTED) rather than a bad value (INVALID_ARGUMENT)
  std::string field;      // JSON path in the spec, e.g. "triaxial.max_axial_strain"
  std::string range;      // what is allowed, with unit (for a limit: the limit)
  std::string got;        // the value given
  std::string message;    // one line naming the field, its range and the value given
};

// Fills unset fields with their defaults (the paper's Table 1 and the protocol defaults).
pendular::v1::ExperimentSpec with_defaults(pendular::v1::ExperimentSpec spec);
// Checks a defaulted spec: the daemon's limits first, then core's validator (experiments::check)
// on the translated spec. The first failure names the field and its range. A spec that passes runs
// (the worker's to_* and run_* accept it).
std::optional<SpecError> validate(const pendular::v1::ExperimentSpec& spec, const ExperimentLimits& limits);
// isotropic, triaxial or swcc.
std::string kind_of(const pendular::v1::ExperimentSpec& spec);

experiments::IsotropicSpec to_isotropic(const pendular::v1::ExperimentSpec& spec);
experiments::TriaxialSpec to_triaxial(const pendular::v1::ExperimentSpec& spec);
// Suction path: the dry preparation (scene, material, preparation tolerances), the liquid
// (fluid.theta_deg, gamma, menisci; fluid.suction_pa unused) and swcc.suctions_pa at swcc.pressure_pa.
experiments::SwccSpec to_swcc(const pendular::v1::ExperimentSpec& spec);

}  // namespace pendular::server
