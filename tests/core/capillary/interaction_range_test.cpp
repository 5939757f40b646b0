#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "bridge/branch.h"
#include "dem/pair_list.h"
#include "fixtures.h"
#include "capillary/capillary_pair.h"
#include "capillary/interaction_range.h"

namespace pendular::capillary {
namespace {

TEST(InteractionRange, PerMode) {
  const tables::BridgeTable& t = test::scene_table();
  EXPECT_EQ(interaction_range_factor(MeniscusMode::dry, t), 0.0);
  EXPECT_EQ(interaction_range_factor(MeniscusMode::contacts_only, t), 0.0);
  const double stretched = interaction_range_factor(MeniscusMode::contacts_then_stretched, t);
  EXPECT_EQ(interaction_range_factor(MeniscusMode::all_admissible, t), stretched);
  EXPECT_EQ(interaction_range_factor(MeniscusMode::all_admissible, tables::BridgeTable{}), 0.0);

  // An upper bound of d*_rupt over the domain, and not a loose one: the largest rupture distance
  // of the scene (direct solve at the domain corner r = 1, u* = u*min, the largest bridges) is
  // within 5 % of it.
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(0, 1);
  double seen = 0;
  for (int k = 0; k < 4000; ++k) {
    const double r = 1 + (t.r_max() - 1) * U(g), u = t.ustar_min() + (t.ustar_max() - t.ustar_min()) * U(g);
    if (!t.in_domain(r, u)) continue;
    seen = std::max(seen, t.rupture_distance(r, u));
    ASSERT_LE(t.rupture_distance(r, u), stretched) << r << " " << u;
  }
  const double corner = bridge::rupture(1.0, test::kTheta, t.ustar_min()).dstar_rupture;
  EXPECT_LE(corner, stretched);
  EXPECT_GE(seen, 0.9 * corner);
  EXPECT_LE(stretched, 1.05 * corner) << "corner d*_rupt " << corner;
  std::cout << "range factor " << stretched << ", corner d*_rupt " << corner << ", sampled max " << seen << "\n";
}

// With the range factor, every pair the life cycle can hold is within the neighbour list's cutoff
// (before the skin): a meniscus never drops out of the list while it exists.
TEST(InteractionRange, NeighbourCutoffCoversEveryMeniscus) {
  const CapillaryParams p = test::params(MeniscusMode::all_admissible);
  dem::NeighborSettings s;
  s.range_factor = interaction_range_factor(p.mode, *p.table);
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> R(test::kRmin, test::kRmax);
  for (int k = 0; k < 500; ++k) {
    const double r1 = R(g), r2 = R(g);
    const double big = std::max(r1, r2);
    const double cutoff = dem::PairList::list_cutoff(r1, r2, s);
    // Just beyond the cutoff: no meniscus may exist.
    Meniscus m;
    const CapillaryResult res = capillary_pair(p, r1, r2, cutoff - r1 - r2 + 1e-9 * big, false, m);
    ASSERT_EQ(res.status, CapillaryStatus::none) << r1 << " " << r2;
  }
}

}  // namespace
}  // namespace pendular::capillary
