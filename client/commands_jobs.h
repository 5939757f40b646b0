// Experiments through the daemon's queue: submit, jobs, status, watch,
// cancel, results, summary and plot.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "context.h"

namespace pendular::client {

void add_job_commands(CLI::App& app, Context& ctx, std::function<int()>& action);

}  // namespace pendular::client
