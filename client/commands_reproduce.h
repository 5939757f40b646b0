// `pendular reproduce`: the paper's study (Duriez & Wan) through the daemon, in one command that
// submits what each asked item needs, waits with a progress line and writes a report beside the
// paper's numbers. Resumable: every submission carries an idempotency key derived from its spec,
// so a rerun finds the jobs it already made instead of making them again.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "context.h"

namespace pendular::client {

void add_reproduce_command(CLI::App& app, Context& ctx, std::function<int()>& action);

}  // namespace pendular::client
