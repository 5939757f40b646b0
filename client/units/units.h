// Quantities typed by people: "0.0145mm", "20kPa", "0.073", "1e-5m".
// Used by both command lines (pendular and pendular-run); no gRPC inside.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace pendular::units {

// Thrown with a one-line message naming the flag and what it accepts.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A plain finite number. `flag` names the option in error messages.
double parse_number(const std::string& text, const std::string& flag);
// A length in metres: suffix m, mm, um (or µm), nm; a bare number is metres.
double parse_length_m(const std::string& text, const std::string& flag);
// A pressure in pascals: suffix Pa, kPa, MPa; a bare number is pascals.
double parse_pressure_pa(const std::string& text, const std::string& flag);
// A comma-separated list of pressures, e.g. "20kPa,300kPa".
std::vector<double> parse_pressure_list_pa(const std::string& text, const std::string& flag);
// A comma-separated list of plain numbers, e.g. "0,20,40".
std::vector<double> parse_number_list(const std::string& text, const std::string& flag);
// True when the text carries a length suffix (so it is dimensional).
bool has_length_unit(const std::string& text);

}  // namespace pendular::units
