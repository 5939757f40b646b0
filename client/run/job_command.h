// pendular-run job: runs the spec file of a daemon's job (the Slurm executor's sbatch script calls
// it on a node) through core's one runner, and writes the result file the daemon ingests
// (RunOutput with its size and CRC-32, written whole or not at all), a progress file it reads
// for `pendular watch`, and optionally the result directory of the common layout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

struct JobArgs {
  std::string spec, result, progress, job_id, out_dir;
  int threads = 0;  // 0: the spec's own
  // --vtk DIR: the spec's VTK records (outputs.vtk_interval) go there, bounded like the daemon's.
  std::string vtk_dir;
  std::size_t vtk_max_records = 0;
  std::uint64_t vtk_max_bytes = 0;
};

CLI::App* add_job_command(CLI::App& app, JobArgs& args);
// Exit codes: 0 succeeded, 1 the run failed or was cancelled (SIGTERM, as scancel sends), 2 the
// spec is unreadable or invalid. The result file says which in every case where one was asked.
int run_job_command(const JobArgs& args);
