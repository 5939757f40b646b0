// Runs a command to completion with a time limit, capturing stdout and stderr: how the Slurm
// executor calls sbatch, squeue, scontrol and scancel (no shell, arguments passed as they are).
#pragma once

#include <string>
#include <vector>

namespace pendular::server {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal or by the time limit, or could not start
  bool timed_out = false;
  std::string out, err;
};

// `argv[0]` is looked up on PATH. The child starts with no signals blocked and stdin on /dev/null.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_s);

}  // namespace pendular::server
