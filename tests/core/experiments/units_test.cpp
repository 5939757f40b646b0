#include <gtest/gtest.h>

#include "experiments/units.h"

namespace pendular::experiments {
namespace {

TEST(Units, PressureSuffixes) {
  EXPECT_DOUBLE_EQ(parse_pressure_pa("20kPa", "--confining", 100, 1e7), 20e3);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("0.5MPa", "--confining", 100, 1e7), 0.5e6);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("1500 Pa", "--confining", 100, 1e7), 1500.0);
  EXPECT_DOUBLE_EQ(parse_pressure_pa("2500", "--confining", 100, 1e7), 2500.0);
}

TEST(Units, ErrorsNameFieldAndRange) {
  for (const char* bad : {"20kpsi", "abc", "", "50", "20GPa"}) {
    try {
      parse_pressure_pa(bad, "--confining", 100, 1e7);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("--confining", 0), 0u) << m;
      EXPECT_NE(m.find("allowed range"), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace pendular::experiments
