#include "experiments/units.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace pendular::experiments {

namespace {
std::string range_text(double lo, double hi) {
  char b[128];
  std::snprintf(b, sizeof b, "allowed range %g Pa to %g Pa (suffix Pa, kPa or MPa)", lo, hi);
  return b;
}
}  // namespace

double parse_pressure_pa(std::string_view text, std::string_view field, double min_pa, double max_pa) {
  const std::string s(text);
  const std::string f(field);
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || errno != 0 || !std::isfinite(v)) {
    throw std::invalid_argument(f + ": '" + s + "' is not a pressure; " + range_text(min_pa, max_pa));
  }
  std::string unit(end);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  double scale = 0.0;
  if (unit.empty() || unit == "Pa" || unit == "pa") {
    scale = 1.0;
  } else if (unit == "kPa" || unit == "kpa" || unit == "KPa") {
    scale = 1e3;
  } else if (unit == "MPa" || unit == "mpa") {
    scale = 1e6;
  } else {
    throw std::invalid_argument(f + ": unknown unit '" + unit + "'; " + range_text(min_pa, max_pa));
  }
  const double pa = v * scale;
  if (!(pa >= min_pa && pa <= max_pa)) {
    throw std::invalid_argument(f + ": " + s + " is out of range; " + range_text(min_pa, max_pa));
  }
  return pa;
}

}  // namespace pendular::experiments
