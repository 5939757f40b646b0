// Logging for pendulard: spdlog to stderr and to a rotating file in the data
// directory, so a crash can be read after the terminal is gone.
#pragma once

#include <string>

namespace pendular::server {

// `level` is one of trace, debug, info, warn, error, critical, off.
// Throws std::invalid_argument naming the allowed values when it is not.
void setup_logging(const std::string& data_dir, const std::string& level);

}  // namespace pendular::server
