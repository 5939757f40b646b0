// Quantities typed by people: "0.0145mm", "20kPa", "1e-5 m". The one parser of both command lines
// (pendular and pendular-run); no gRPC, no CLI library inside.
//
// A dimensional value must carry its unit: a bare number is refused (never read as SI), naming the
// units accepted; only a bare 0 is taken (zero in every unit; a campaign's dry suction). Units are case-insensitive, the same in both programs: kPa = kpa = KPA, and so
// "mpa" is MPa (nobody gives a suction in millipascals). Whitespace between number and unit is fine.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace pendular::units {

// Thrown with a one-line message that starts with the flag and says what it accepts.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A plain finite number (no unit). `flag` names the option in error messages.
double parse_number(const std::string& text, const std::string& flag);
// A length in metres: unit m, mm, um (or µm), nm.
double parse_length_m(const std::string& text, const std::string& flag);
// A pressure in pascals: unit Pa, kPa, MPa.
double parse_pressure_pa(const std::string& text, const std::string& flag);
// The same, and within [min_pa, max_pa] (else UnitError naming the range).
double parse_pressure_pa(const std::string& text, const std::string& flag, double min_pa, double max_pa);
// An elastic modulus in pascals (a contact's Y, a sphere's E): unit Pa, kPa, MPa, GPa.
double parse_modulus_pa(const std::string& text, const std::string& flag);
// A comma-separated list of pressures, e.g. "20kPa,300kPa"; an entry is named "<flag>[i]" in errors.
std::vector<double> parse_pressure_list_pa(const std::string& text, const std::string& flag);
// A comma-separated list of plain numbers, e.g. "0,20,40".
std::vector<double> parse_number_list(const std::string& text, const std::string& flag);
// A surface tension in N/m: unit N/m or mN/m, e.g. 0.073N/m or 72.8mN/m.
double parse_surface_tension_n_per_m(const std::string& text, const std::string& flag);
// True when the text ends in a length unit (so it is dimensional).
bool has_length_unit(const std::string& text);

}  // namespace pendular::units
