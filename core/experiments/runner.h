// One entry point from a spec to a result, whatever the protocol. The daemon's workers, the Slurm
// executor (through `pendular-run job`) and pendular-run's own subcommands all call run_experiment.
// A new protocol adds its spec to ExperimentSpec and one overload of to_run_result in runner.cpp;
// nothing that queues or stores jobs changes.
#pragma once

#include <optional>
#include <variant>

#include "experiments/isotropic.h"
#include "experiments/observer.h"
#include "experiments/run_result.h"
#include "experiments/swcc.h"
#include "experiments/triaxial.h"
#include "experiments/validate.h"

namespace pendular::experiments {

using ExperimentSpec = std::variant<IsotropicSpec, TriaxialSpec, SwccSpec>;

// "isotropic", "triaxial" or "swcc".
const char* kind_of(const ExperimentSpec& spec);
// Core's validator for whichever protocol the spec holds (experiments/validate.h).
std::optional<FieldError> check(const ExperimentSpec& spec);
// Where every wet phase of the spec takes its scene bridge table from (e.g. a daemon's cache).
void set_table_provider(ExperimentSpec& spec, const TableProvider& provider);

// Runs the protocol. A cancelled run returns with `cancelled` set and what was measured so far; a
// run that ends without converging returns with `failure` saying why. Throws std::invalid_argument
// for a spec check() refuses, std::runtime_error for a fault of the run itself.
// `cache` (optional, must outlive the call): where a triaxial test finds and leaves its dry
// prepared sample (run_triaxial, experiments/prepared_sample.h); the other protocols ignore it.
RunResult run_experiment(const ExperimentSpec& spec, Observer& observer, SampleCache* cache = nullptr);

// The protocols' own results as the one result type.
RunResult to_run_result(IsotropicResult&& r, const IsotropicSpec& spec);
RunResult to_run_result(TriaxialResult&& r, const TriaxialSpec& spec);
RunResult to_run_result(SwccResult&& r, const SwccSpec& spec);

}  // namespace pendular::experiments
