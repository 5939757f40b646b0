#include "units.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace pendular::units {
namespace {

struct Split {
  double value;
  std::string unit;
};

// Splits "12.5kPa" into 12.5 and "kPa"; rejects text with no leading number.
Split split(const std::string& text, const std::string& flag, const std::string& accepts) {
  std::string t;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) t += c;
  const char* begin = t.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || t.empty())
    throw UnitError(flag + " must be " + accepts + ", got '" + text + "'");
  if (!std::isfinite(v)) throw UnitError(flag + " must be finite, got '" + text + "'");
  return {v, std::string(end)};
}

}  // namespace

double parse_number(const std::string& text, const std::string& flag) {
  auto s = split(text, flag, "a number");
  if (!s.unit.empty()) throw UnitError(flag + " must be a plain number, got '" + text + "'");
  return s.value;
}

bool has_length_unit(const std::string& text) {
  for (const char* u : {"mm", "um", "µm", "nm", "m"}) {
    const std::string suf(u);
    if (text.size() > suf.size() && text.compare(text.size() - suf.size(), suf.size(), suf) == 0) return true;
  }
  return false;
}

double parse_length_m(const std::string& text, const std::string& flag) {
  const std::string accepts = "a length such as 0.0145mm, 14.5um or 1.45e-5m";
  auto s = split(text, flag, accepts);
  double scale;
  if (s.unit.empty() || s.unit == "m") scale = 1;
  else if (s.unit == "mm") scale = 1e-3;
  else if (s.unit == "um" || s.unit == "µm") scale = 1e-6;
  else if (s.unit == "nm") scale = 1e-9;
  else throw UnitError(flag + " must be " + accepts + " (units m, mm, um, nm), got '" + text + "'");
  return s.value * scale;
}

double parse_pressure_pa(const std::string& text, const std::string& flag) {
  const std::string accepts = "a pressure such as 20kPa, 300000Pa or 1MPa";
  auto s = split(text, flag, accepts);
  double scale;
  if (s.unit.empty() || s.unit == "Pa") scale = 1;
  else if (s.unit == "kPa") scale = 1e3;
  else if (s.unit == "MPa") scale = 1e6;
  else throw UnitError(flag + " must be " + accepts + " (units Pa, kPa, MPa), got '" + text + "'");
  return s.value * scale;
}

namespace {
template <typename F>
std::vector<double> parse_list(const std::string& text, const std::string& flag, F one) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    auto comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(one(item, flag));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
}  // namespace

std::vector<double> parse_pressure_list_pa(const std::string& text, const std::string& flag) {
  return parse_list(text, flag, parse_pressure_pa);
}

std::vector<double> parse_number_list(const std::string& text, const std::string& flag) {
  return parse_list(text, flag, parse_number);
}

}  // namespace pendular::units
