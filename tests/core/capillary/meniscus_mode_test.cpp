#include <gtest/gtest.h>

#include <string>

#include "fixtures.h"
#include "capillary/capillary_params.h"
#include "capillary/meniscus_mode.h"

namespace pendular::capillary {
namespace {

TEST(MeniscusMode, NamesRoundTrip) {
  for (MeniscusMode m : {MeniscusMode::dry, MeniscusMode::contacts_only, MeniscusMode::contacts_then_stretched,
                         MeniscusMode::all_admissible}) {
    const auto back = parse_meniscus_mode(to_string(m));
    ASSERT_TRUE(back.has_value()) << to_string(m);
    EXPECT_EQ(*back, m);
  }
  EXPECT_STREQ(to_string(MeniscusMode::contacts_then_stretched), "contacts_then_stretched");
  EXPECT_EQ(kDefaultMeniscusMode, MeniscusMode::contacts_then_stretched);
  EXPECT_TRUE(has_history(MeniscusMode::contacts_then_stretched));
  EXPECT_FALSE(has_history(MeniscusMode::all_admissible));
}

TEST(MeniscusMode, ParseRejectsOtherText) {
  EXPECT_FALSE(parse_meniscus_mode("").has_value());
  EXPECT_FALSE(parse_meniscus_mode("Dry").has_value());
  EXPECT_FALSE(parse_meniscus_mode("contacts").has_value());
  EXPECT_FALSE(parse_meniscus_mode("all_admissible ").has_value());
}

TEST(CapillaryParams, ValidateNamesTheField) {
  CapillaryParams dry{0, 0, 0, MeniscusMode::dry, nullptr};
  EXPECT_FALSE(validate(dry).has_value());  // dry needs nothing

  EXPECT_FALSE(validate(test::params()).has_value());

  CapillaryParams p = test::params();
  p.table = nullptr;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->field, "table");

  p = test::params();
  p.theta_deg = 30;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->field, "theta_deg");

  p = test::params();
  p.suction_pa = 30e3;  // the table was built for 20 kPa only
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->field, "suction_pa");
  EXPECT_NE(validate(p)->message.find("20000"), std::string::npos) << validate(p)->message;

  p = test::params();
  p.gamma_n_per_m = 0.05;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->field, "gamma_n_per_m");

  p = test::params();
  p.suction_pa = -1;
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_EQ(validate(p)->field, "suction_pa");
}

}  // namespace
}  // namespace pendular::capillary
