// Numbers in error messages: six significant digits, the way a person reads them.
#pragma once

#include <cstdio>
#include <string>

namespace pendular::server {

inline std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace pendular::server
