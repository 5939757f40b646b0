#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.h"
#include "tables/spec.h"

namespace pendular::tables {
namespace {

using test::paper_scene;

TEST(TableSpec, PaperSceneIsValid) { EXPECT_FALSE(validate(paper_scene()).has_value()); }

TEST(TableSpec, EachFieldIsValidatedAndNamed) {
  struct Case {
    const char* field;
    void (*mutate)(TableSpec&);
  };
  const Case cases[] = {
      {"theta_deg", [](TableSpec& s) { s.theta_deg = 90; }},
      {"theta_deg", [](TableSpec& s) { s.theta_deg = NAN; }},
      {"rmin_m", [](TableSpec& s) { s.rmin_m = 0; }},
      {"rmax_m", [](TableSpec& s) { s.rmax_m = s.rmin_m / 2; }},
      {"rmax_m", [](TableSpec& s) { s.rmax_m = s.rmin_m * 25; }},
      {"suctions_pa", [](TableSpec& s) { s.suctions_pa.clear(); }},
      {"suctions_pa", [](TableSpec& s) { s.suctions_pa = {-1}; }},
      {"suctions_pa", [](TableSpec& s) { s.suctions_pa = {1e8}; }},  // u* > 2e4
      {"gamma_n_per_m", [](TableSpec& s) { s.gamma_n_per_m = 0; }},
      {"rel_accuracy", [](TableSpec& s) { s.rel_accuracy = 1e-9; }},
      {"rel_accuracy", [](TableSpec& s) { s.rel_accuracy = INFINITY; }},
  };
  for (const Case& c : cases) {
    TableSpec s = paper_scene();
    c.mutate(s);
    const auto e = validate(s);
    ASSERT_TRUE(e.has_value()) << c.field;
    EXPECT_EQ(e->field, c.field);
    EXPECT_NE(e->message.find(c.field), std::string::npos) << e->message;
  }
}

TEST(TableSpec, BlanketNeedsNoSuctions) {
  TableSpec s = paper_scene();
  s.blanket = true;
  s.suctions_pa.clear();
  EXPECT_FALSE(validate(s).has_value());
}

TEST(SpecKey, StableAndHex) {
  const std::string k = spec_key(paper_scene());
  EXPECT_EQ(k.size(), 16u);
  EXPECT_EQ(k.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(k, spec_key(paper_scene()));
  // Canonicalised: the order and repetition of suctions do not matter, -0 equals 0.
  TableSpec a = paper_scene(), b = paper_scene();
  a.suctions_pa = {10e3, 20e3};
  b.suctions_pa = {20e3, 10e3, 20e3};
  EXPECT_EQ(spec_key(a), spec_key(b));
  a.theta_deg = 0.0;
  b.theta_deg = -0.0;
  EXPECT_EQ(spec_key(a), spec_key(b));
  // The canonical text carries both versions.
  const std::string c = canonical_spec(paper_scene());
  EXPECT_NE(c.find(kBridgeSolverVersion), std::string::npos);
  EXPECT_NE(c.find("format=" + std::to_string(kTableFormatVersion)), std::string::npos);
}

TEST(SpecKey, ChangesWithEveryField) {
  const std::string base = spec_key(paper_scene());
  auto differs = [&](void (*m)(TableSpec&)) {
    TableSpec s = paper_scene();
    m(s);
    return spec_key(s) != base;
  };
  EXPECT_TRUE(differs([](TableSpec& s) { s.theta_deg = 20.000000001; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.rmin_m *= 1.0000001; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.rmax_m *= 1.0000001; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.suctions_pa = {20e3 + 1e-6}; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.suctions_pa = {20e3, 30e3}; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.gamma_n_per_m = 0.072; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.rel_accuracy = 1e-5; }));
  EXPECT_TRUE(differs([](TableSpec& s) { s.blanket = true; }));
}

}  // namespace
}  // namespace pendular::tables
