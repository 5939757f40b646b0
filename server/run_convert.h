// The one place where an experiment's spec and result cross between protobuf and core: the
// daemon's local workers, its Slurm executor's ingest and `pendular-run job` all go through here.
// Also the result file `pendular-run job --result` writes: RunOutput with its size and CRC-32.
#pragma once

#include <chrono>
#include <string>

#include "experiments/runner.h"
#include "pendular/v1/experiments.pb.h"
#include "pendular/v1/runner.pb.h"

namespace pendular::server {

// A spec that passed validate() (defaults applied) as core's spec.
experiments::ExperimentSpec to_core_spec(const pendular::v1::ExperimentSpec& spec);

void to_proto(const experiments::RunSummary& s, pendular::v1::ResultSummary* out);
void to_proto(const experiments::SeriesRecord& r, pendular::v1::SeriesRow* out);
void to_proto(const experiments::RunResult& r, pendular::v1::RunOutput* out);

// Runs a validated spec through core's one runner and returns its outcome as protobuf.
// `provider` (may be empty) supplies wet scene tables, `cache` (may be null) prepared triaxial
// samples. Throws what run_experiment throws.
pendular::v1::RunOutput run_spec(const pendular::v1::ExperimentSpec& spec, experiments::Observer& observer,
                                 const experiments::TableProvider& provider = {},
                                 experiments::SampleCache* cache = nullptr);

// Turns core's per-phase progress into one job's JobProgress: the fraction of the whole job (a
// triaxial's preparation counts for a fixed share), never running backwards, and an ETA from the
// elapsed wall time. The local workers and `pendular-run job --progress` share it.
class JobProgressTracker {
 public:
  JobProgressTracker(std::string job_id, std::string kind);
  pendular::v1::JobProgress update(const experiments::Progress& p);

 private:
  std::string id_;
  bool triaxial_;
  double last_fraction_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// The result file's bytes for `out`, and back: false (with `why`) for a file that is truncated,
// damaged or not a result file.
std::string encode_run_output(const pendular::v1::RunOutput& out);
bool decode_run_output(const std::string& bytes, pendular::v1::RunOutput* out, std::string* why);

// Writes `bytes` to `path` through `path.partial`, fsync and rename: a reader sees the whole file
// or none. Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& bytes);
// The whole file; throws std::runtime_error naming the path when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace pendular::server
