// `pendular bridge solve|at|rupture|sweep|compare`: Laplace–Young queries
// answered by the daemon's BridgeService.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "context.h"

namespace pendular::client {

void add_bridge_commands(CLI::App& app, Context& ctx, std::function<int()>& action);

}  // namespace pendular::client
