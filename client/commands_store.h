// `pendular backup`.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "context.h"

namespace pendular::client {

// Adds the subcommands to `app`; each sets `action` when chosen.
void add_store_commands(CLI::App& app, Context& ctx, std::function<int()>& action);

}  // namespace pendular::client
