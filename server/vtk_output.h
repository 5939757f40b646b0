// A spec's VTK records (outputs.vtk_interval): what they mean for each protocol, their checks
// (core's check(VtkOutput) and this daemon's per-job bounds), and the manifest of a finished
// series (each file's size and zlib CRC-32). The daemon's local workers, its Slurm ingest and
// `pendular-run job --vtk` share these.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "experiment_spec.h"
#include "experiments/vtk_recorder.h"
#include "pendular/v1/experiments.pb.h"
#include "pendular/v1/files.pb.h"

namespace pendular::server {

// Does the spec ask for VTK records (outputs.vtk_interval > 0)?
bool wants_vtk(const pendular::v1::ExperimentSpec& spec);

// outputs.vtk_interval: 0, or for a triaxial an axial strain in core's range, for isotropic and
// swcc a whole number of steps in core's range (INVALID_ARGUMENT naming outputs.vtk_interval); and
// for a triaxial at most --max-vtk-records records (RESOURCE_EXHAUSTED). Isotropic and swcc runs
// are bounded while they run (their record count depends on the servo).
std::optional<SpecError> check_vtk_output(const pendular::v1::ExperimentSpec& spec, const ExperimentLimits& limits);

// The most records a triaxial of this spec writes: the prepared sample, one every vtk_interval of
// axial strain from zero, and the last.
long long triaxial_vtk_records(const pendular::v1::ExperimentSpec& spec);

// Core's recorder settings for a checked spec that wants VTK, writing into `dir`, bounded by
// `max_records` and `max_bytes` (0: unbounded).
experiments::VtkOutput vtk_output_of(const pendular::v1::ExperimentSpec& spec, const std::string& dir,
                                     std::size_t max_records, std::uint64_t max_bytes);

// Size and CRC-32 of each of `files` (relative to `dir`), read back from disk. Throws
// std::runtime_error naming a file that cannot be read.
std::vector<pendular::v1::VtkFile> digest_files(const std::string& dir, const std::vector<std::string>& files);

}  // namespace pendular::server
