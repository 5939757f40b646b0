// `pendular table build|list|query|export`: scene bridge tables held by the daemon.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "context.h"

namespace pendular::client {

void add_table_commands(CLI::App& app, Context& ctx, std::function<int()>& action);

}  // namespace pendular::client
