// The one unit parser of both command lines: every unit and its scale, case-insensitivity, bare
// numbers refused naming the units, and one-line errors that start with the flag.
#include "units.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using pendular::units::parse_length_m;
using pendular::units::parse_modulus_pa;
using pendular::units::parse_number;
using pendular::units::parse_number_list;
using pendular::units::parse_pressure_list_pa;
using pendular::units::parse_pressure_pa;
using pendular::units::parse_surface_tension_n_per_m;
using pendular::units::UnitError;

std::string error_of(auto f) {
  try {
    f();
  } catch (const UnitError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Units, PressuresInEveryUnitAndCase) {
  EXPECT_DOUBLE_EQ(parse_pressure_pa("20kPa", "--suction"), 20e3);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("20kpa", "--suction"), 20e3);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("20 KPA", "--suction"), 20e3);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("1500Pa", "--suction"), 1500.0);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("1500 pa", "--suction"), 1500.0);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("0.5MPa", "--suction"), 0.5e6);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("0.5mpa", "--suction"), 0.5e6);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("-5kPa", "--suction"), -5e3);  // the sign is the validator's to judge
  EXPECT_DOUBLE_EQ(parse_pressure_pa("2e1kPa", "--suction"), 20e3);
}

// A modulus takes GPa besides the pressure units (a pressure does not: see the errors below).
TEST(Units, ModuliInEveryUnitAndCase) {
  EXPECT_DOUBLE_EQ(parse_modulus_pa("50MPa", "--young"), 50e6);
  EXPECT_DOUBLE_EQ(parse_modulus_pa("0.1GPa", "--young"), 1e8);
  EXPECT_DOUBLE_EQ(parse_modulus_pa("70 gpa", "--young"), 70e9);
  EXPECT_DOUBLE_EQ(parse_modulus_pa("5e4kPa", "--young"), 50e6);
  EXPECT_DOUBLE_EQ(parse_modulus_pa("1000Pa", "--young"), 1e3);
  EXPECT_EQ(error_of([] { parse_modulus_pa("50", "--young"); }), "--young: 50 has no unit; give one of Pa, kPa, MPa, GPa");
  EXPECT_NE(error_of([] { parse_modulus_pa("50 psi", "--young"); }).find("unknown unit 'psi'"), std::string::npos);
}

TEST(Units, LengthsInEveryUnitAndCase) {
  EXPECT_DOUBLE_EQ(parse_length_m("1m", "--r1"), 1.0);
  EXPECT_DOUBLE_EQ(parse_length_m("0.0145mm", "--r1"), 0.0145e-3);
  EXPECT_DOUBLE_EQ(parse_length_m("0.0145 MM", "--r1"), 0.0145e-3);
  EXPECT_DOUBLE_EQ(parse_length_m("14.5um", "--r1"), 14.5e-6);
  EXPECT_DOUBLE_EQ(parse_length_m("14.5\u00b5m", "--r1"), 14.5e-6);  // micro sign
  EXPECT_DOUBLE_EQ(parse_length_m("14.5\u03bcm", "--r1"), 14.5e-6);  // Greek mu
  EXPECT_DOUBLE_EQ(parse_length_m("300nm", "--r1"), 300e-9);
}

// A dimensional value without a unit is refused, never read as SI.
TEST(Units, BareNumbersAreRefusedNamingTheUnits) {
  EXPECT_EQ(error_of([] { parse_pressure_pa("20", "--suction"); }), "--suction: 20 has no unit; give one of Pa, kPa, MPa");
  EXPECT_EQ(error_of([] { parse_length_m("1", "--r1"); }), "--r1: 1 has no unit; give one of m, mm, um, µm, nm");
  EXPECT_EQ(parse_pressure_pa("0", "--suction"), 0.0) << "zero is zero in every unit";
  EXPECT_EQ(parse_pressure_list_pa("0,20kPa", "--suction"), (std::vector<double>{0, 20e3}));
  const std::string list = error_of([] { parse_pressure_list_pa("20kPa,300", "--suction"); });
  EXPECT_EQ(list, "--suction[1]: 300 has no unit; give one of Pa, kPa, MPa");
}

TEST(Units, ErrorsAreOneLineStartingWithTheFlag) {
  for (const char* bad : {"20kpsi", "abc", "", "20 bar", "kPa", "inf kPa", "nan Pa", "1e999kPa", "20GPa"}) {
    const std::string m = error_of([&] { parse_pressure_pa(bad, "--confining"); });
    EXPECT_EQ(m.rfind("--confining", 0), 0u) << bad << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_NE(error_of([] { parse_pressure_pa("20 bar", "--confining"); }).find("unknown unit 'bar'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_length_m("2 furlongs", "--rmin"); }).find("m, mm, um"), std::string::npos);
  EXPECT_NE(error_of([] { parse_pressure_list_pa("1kPa,,2kPa", "--suctions"); }).find("--suctions[1]: empty"),
            std::string::npos);
}

TEST(Units, RangesAreCheckedInPascals) {
  EXPECT_DOUBLE_EQ(parse_pressure_pa("0.1kPa", "--confining", 100, 10e6), 100.0);
  const std::string m = error_of([] { parse_pressure_pa("50Pa", "--confining", 100, 10e6); });
  EXPECT_EQ(m.rfind("--confining: 50Pa is 50 Pa, outside [100, 1e+07] Pa", 0), 0u) << m;
}

TEST(Units, PlainNumbersTakeNoUnit) {
  EXPECT_DOUBLE_EQ(parse_number("0.5", "--stiffness-ratio"), 0.5);
  EXPECT_NE(error_of([] { parse_number("20deg", "--theta"); }).find("plain number"), std::string::npos);
  EXPECT_EQ(parse_number_list("0, 20,40", "--theta"), (std::vector<double>{0, 20, 40}));
}

}  // namespace

TEST(Units, SurfaceTensionNeedsItsUnit) {
  EXPECT_DOUBLE_EQ(parse_surface_tension_n_per_m("0.073N/m", "--gamma"), 0.073);
  EXPECT_DOUBLE_EQ(parse_surface_tension_n_per_m("72.8 mN/m", "--gamma"), 72.8e-3);
  EXPECT_DOUBLE_EQ(parse_surface_tension_n_per_m("0.05n/m", "--gamma"), 0.05);
  try {
    parse_surface_tension_n_per_m("0.073", "--gamma");
    FAIL() << "a bare surface tension was taken";
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find("--gamma"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("N/m, mN/m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_surface_tension_n_per_m("0.073kPa", "--gamma"), UnitError);
}
