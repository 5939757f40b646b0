// A spec's own packing (scene.packing): the file's text travels inside the spec, is bounded by the
// daemon's --max-packing-mb, parsed by core (dem::parse_packing) and checked by core's one
// validator (experiments/validate.h, through to_isotropic). Pure functions of the spec.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "dem/packing_io.h"
#include "experiment_spec.h"
#include "pendular/v1/experiments.pb.h"

namespace pendular::server {

// The daemon's part of a packing's checks, before core's: its size (RESOURCE_EXHAUSTED naming
// scene.packing.content and pendulard --max-packing-mb), that it parses (INVALID_ARGUMENT naming
// scene.packing and the file's line or atom), and its particle count (RESOURCE_EXHAUSTED against
// --max-particles). Nothing for a spec without a packing.
std::optional<SpecError> check_scene_packing(const pendular::v1::ExperimentSpec& spec, const ExperimentLimits& limits);

// The parsed packing of a spec that passed check_scene_packing (masses from the spec's material
// density); null without one. Throws std::runtime_error (the parser's words) for one that does not parse.
std::shared_ptr<const dem::Packing> scene_packing(const pendular::v1::ExperimentSpec& spec);

// The name a packing's messages start with: scene.packing.name, else "packing".
std::string packing_name(const pendular::v1::ScenePacking& p);

// For specs the daemon hands back (GetJob, ListJobs): the packing's content left out, its size and
// CRC-32 in its place, so a page of jobs stays small.
void leave_out_packing_content(pendular::v1::ExperimentSpec* spec);

}  // namespace pendular::server
