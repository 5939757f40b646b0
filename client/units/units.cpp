#include "units.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pendular::units {
namespace {

struct Unit {
  const char* name;  // as printed, and compared case-insensitively
  double scale;      // to SI
  bool listed = true;  // named in error messages (one spelling of each unit)
};
constexpr Unit kPressure[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}};
// A modulus also takes GPa (a grain's E); a pressure does not (no stress of this tool is that large).
constexpr Unit kModulus[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}};
constexpr Unit kTension[] = {{"N/m", 1.0}, {"mN/m", 1e-3}};
// "µm" twice: the micro sign (U+00B5) and the Greek mu (U+03BC) look the same.
constexpr Unit kLength[] = {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}, {"\u00b5m", 1e-6}, {"\u03bcm", 1e-6, false}, {"nm", 1e-9}};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

template <std::size_t N>
std::string names(const Unit (&units)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (!units[i].listed) continue;
    if (!out.empty()) out += ", ";
    out += units[i].name;
  }
  return out;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

struct Split {
  double value;
  std::string unit;
};

// "12.5 kPa" -> 12.5 and "kPa"; refuses text without a leading finite number.
Split split(const std::string& text, const std::string& flag, const std::string& what) {
  const std::string t = trim(text);
  const char* begin = t.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = t.empty() ? 0.0 : std::strtod(begin, &end);
  if (t.empty() || end == begin) throw UnitError(flag + ": '" + text + "' is not " + what);
  if (!std::isfinite(v) || errno == ERANGE) throw UnitError(flag + ": '" + text + "' is not finite");
  return {v, trim(std::string(end))};
}

template <std::size_t N>
double with_unit(const std::string& text, const std::string& flag, const Unit (&units)[N], const char* what,
                 const char* example) {
  const std::string accepted = names(units);
  const Split s = split(text, flag, std::string(what) + " (give a number and one of " + accepted + ", e.g. " + example + ")");
  if (s.unit.empty() && s.value == 0) return 0.0;  // zero is zero in every unit
  if (s.unit.empty()) throw UnitError(flag + ": " + trim(text) + " has no unit; give one of " + accepted);
  const std::string u = lower(s.unit);
  for (const Unit& unit : units)
    if (u == lower(unit.name)) return s.value * unit.scale;
  throw UnitError(flag + ": unknown unit '" + s.unit + "' in '" + trim(text) + "'; give one of " + accepted);
}

template <typename F>
std::vector<double> parse_list(const std::string& text, const std::string& flag, F one) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string name = flag + "[" + std::to_string(out.size()) + "]";
    if (trim(item).empty()) throw UnitError(name + ": empty entry in '" + text + "'");
    out.push_back(one(item, name));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

double parse_number(const std::string& text, const std::string& flag) {
  const Split s = split(text, flag, "a number");
  if (!s.unit.empty()) throw UnitError(flag + ": '" + trim(text) + "' must be a plain number (no unit)");
  return s.value;
}

bool has_length_unit(const std::string& text) {
  const std::string t = lower(trim(text));
  for (const Unit& u : kLength) {
    const std::string suf = lower(u.name);
    if (t.size() > suf.size() && t.compare(t.size() - suf.size(), suf.size(), suf) == 0) return true;
  }
  return false;
}

double parse_length_m(const std::string& text, const std::string& flag) {
  return with_unit(text, flag, kLength, "a length", "0.0145mm");
}

double parse_pressure_pa(const std::string& text, const std::string& flag) {
  return with_unit(text, flag, kPressure, "a pressure", "20kPa");
}

double parse_modulus_pa(const std::string& text, const std::string& flag) {
  return with_unit(text, flag, kModulus, "a modulus", "50MPa");
}

double parse_surface_tension_n_per_m(const std::string& text, const std::string& flag) {
  return with_unit(text, flag, kTension, "a surface tension", "0.073N/m");
}

double parse_pressure_pa(const std::string& text, const std::string& flag, double min_pa, double max_pa) {
  const double pa = parse_pressure_pa(text, flag);
  if (!(pa >= min_pa && pa <= max_pa)) {
    char b[160];
    std::snprintf(b, sizeof b, ": %s is %.6g Pa, outside [%.6g, %.6g] Pa", trim(text).c_str(), pa, min_pa, max_pa);
    throw UnitError(flag + b);
  }
  return pa;
}

std::vector<double> parse_pressure_list_pa(const std::string& text, const std::string& flag) {
  return parse_list(text, flag, [](const std::string& t, const std::string& f) { return parse_pressure_pa(t, f); });
}

std::vector<double> parse_number_list(const std::string& text, const std::string& flag) {
  return parse_list(text, flag, parse_number);
}

}  // namespace pendular::units
