// What every subcommand needs: the global flags and the output stream.
#pragma once

#include <ostream>
#include <string>

#include "output.h"
#include "rpc.h"

namespace pendular::client {

struct Context {
  std::string server;
  std::string format_name = "table";
  double timeout_s = 60;
  Security security;
  std::ostream* out = nullptr;
  std::ostream* err = nullptr;

  Format format() const { return parse_format(format_name); }
  Connection connection() const { return connect(server, timeout_s, security); }
};

}  // namespace pendular::client
