// Parsing of quantities with unit suffixes for command lines and specs: "20kPa", "0.02 MPa",
// "20000" (SI by default). Errors name the field and the allowed range.
#pragma once

#include <string>
#include <string_view>

namespace pendular::experiments {

// Pressure in Pa from "<number>[Pa|kPa|MPa]"; throws std::invalid_argument with a one-line message
// "<field>: ..." if malformed or outside [min_pa, max_pa].
double parse_pressure_pa(std::string_view text, std::string_view field, double min_pa, double max_pa);

}  // namespace pendular::experiments
