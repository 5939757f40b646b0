// The pendular command line as a function, so tests can drive it without a
// process: returns the exit code, writes results to `out`, one-line errors to `err`.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace pendular::client {

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace pendular::client
