#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <iostream>
#include <sstream>
#include <string>

#include "bridge/branch.h"
#include "bridge/meniscus_stress.h"
#include "dem/stress.h"
#include "../capillary/fixtures.h"
#include "capillary/capillary_pair.h"
#include "wet/wet_stress.h"

namespace pendular::wet {
namespace {

using namespace pendular::capillary;

using capillary::test::kGamma;
using capillary::test::kSuction;
using capillary::test::kTheta;
using capillary::test::scene_table;

Eigen::Vector3d random_unit(std::mt19937_64& g) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Vector3d v(N(g), N(g), N(g));
  return v.normalized();
}

// p_cap = tr(sigma_cap)/3 of the Eq. (17) tensors equals p_chi + p_gamma of Eq. (18), computed
// from the scalar fields only, for a random set of menisci (unequal radii, contact, overlap and
// stretched bridges, random orientations).
TEST(WetStress, TraceOfEq17EqualsEq18ForRandomMenisci) {
  const CapillaryParams p = capillary::test::params(MeniscusMode::all_admissible);
  WetStress ws(p);
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> R(test::kRmin, test::kRmax), U(0, 1);
  int added = 0;
  for (int k = 0; k < 200; ++k) {
    const double r1 = R(g), r2 = R(g), big = std::max(r1, r2);
    const double drupt = scene_table().rupture_distance(big / std::min(r1, r2), kSuction * big / kGamma);
    const double gap = (U(g) * 1.02 - 0.02) * drupt * big;  // some overlaps
    if (ws.add_pair(r1, r2, (r1 + r2 + gap) * random_unit(g)) == tables::LookupStatus::bridge) ++added;
  }
  EXPECT_EQ(added, 200);
  EXPECT_EQ(ws.menisci(), 200u);
  const double volume_m3 = std::pow(0.5e-3, 3);
  const CapillaryStressReport r = ws.report(volume_m3);
  EXPECT_LT(r.p_chi_pa, 0);  // suction: tensile
  EXPECT_LT(r.p_gamma_pa, 0);
  EXPECT_NEAR(r.p_cap_pa, r.p_chi_pa + r.p_gamma_pa, 1e-12 * std::abs(r.p_cap_pa));
  EXPECT_DOUBLE_EQ(r.p_cap_pa, r.sigma_cap_pa.trace() / 3);
  EXPECT_DOUBLE_EQ(r.eta_cap, std::abs(r.q_cap_pa / r.p_cap_pa));
  EXPECT_GT(r.liquid_volume_m3, 0);
  // Random orientations: nearly isotropic, so eta is small (but the sample is finite).
  EXPECT_LT(r.eta_cap, 0.5);
  // Symmetric tensors.
  EXPECT_LT((r.sigma_cap_pa - r.sigma_cap_pa.transpose()).norm(), 1e-12 * r.sigma_cap_pa.norm());
}

// One isolated bridge between unequal spheres, stretched along z: Eq. (17) and the Love-Weber
// force term are reported side by side. For an equilibrium bridge they are equal (virial identity,
// docs/capillary_stress.md); with interpolated table values they agree to the table's accuracy.
TEST(WetStress, Eq17AndForceBasedSideBySideForOneBridge) {
  const CapillaryParams p = capillary::test::params();
  const double r1 = 0.02e-3, r2 = 0.035e-3;
  const double drupt = scene_table().rupture_distance(r2 / r1, kSuction * r2 / kGamma);
  for (double frac : {0.0, 0.3, 0.8}) {
    WetStress ws(p);
    const double gap = frac * drupt * r2;
    const Eigen::Vector3d l12(0, 0, r1 + r2 + gap);
    ASSERT_EQ(ws.add_pair(r1, r2, l12), tables::LookupStatus::bridge);
    const double v = 1e-12;
    const CapillaryStressReport r = ws.report(v);
    std::ostringstream side;
    side << "d*/d*_rupt " << frac << ": Eq17 diag " << r.sigma_cap_pa.diagonal().transpose()
         << " Pa, forces diag " << r.sigma_cap_forces_pa.diagonal().transpose() << " Pa";
    RecordProperty("side_by_side_" + std::to_string(static_cast<int>(frac * 10)), side.str());
    std::cout << side.str() << "\n";
    const double axial = r.sigma_cap_forces_pa(2, 2);
    ASSERT_LT(axial, 0);  // attraction: tensile
    const double tol = 20 * scene_table().stats().max_rel_err;  // several interpolated inputs
    EXPECT_NEAR(r.sigma_cap_pa(2, 2), axial, tol * std::abs(axial)) << side.str();
    EXPECT_NEAR(r.sigma_cap_pa(0, 0), 0.0, tol * std::abs(axial)) << side.str();
    EXPECT_NEAR(r.sigma_cap_pa(1, 1), 0.0, tol * std::abs(axial)) << side.str();
    // The force tensor is purely axial; eta of a single axial term with p = q/... is 3/... exact:
    EXPECT_EQ(r.sigma_cap_forces_pa(0, 0), 0.0);
    EXPECT_DOUBLE_EQ(r.eta_cap_forces, 3.0);  // p = s_zz/3, q = s_zz
    // The same bridge solved directly: the identity then holds to ~1e-12 (a bridge-layer fact,
    // repeated here to show the residual above is the table's).
    const double ustar = kSuction * r2 / kGamma;
    const auto ref = bridge::at_distance(r2 / r1, kTheta, ustar, gap / r2);
    ASSERT_EQ(ref.status, bridge::Status::ok);
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d e17 = bridge::meniscus_stress_times_volume(ref.bridge, r2, kSuction, kGamma, ez) / v;
    const Eigen::Matrix3d lw = bridge::love_weber_capillary_times_volume(ref.bridge, r2, kGamma, ez) / v;
    EXPECT_NEAR(e17(2, 2), lw(2, 2), 1e-9 * std::abs(lw(2, 2)));
    // And the table-based force term matches the direct one to the table's error bound.
    EXPECT_NEAR(axial, lw(2, 2), scene_table().stats().max_rel_err * std::abs(lw(2, 2)));
  }
}

// The force-based sum uses the DEM's convention (core/dem/stress.h, force_kernel.cpp): the kernel
// accumulates -f1 (x) d with f1 the force on particle 1 and d = l12. Fed the same capillary force,
// a dem::StressAccumulator must give the same tensor.
TEST(WetStress, ForceBasedSumFollowsTheDemConvention) {
  const CapillaryParams p = capillary::test::params(MeniscusMode::all_admissible);
  WetStress ws(p);
  dem::StressAccumulator acc;
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> R(test::kRmin, test::kRmax), U(0, 1);
  for (int k = 0; k < 50; ++k) {
    const double r1 = R(g), r2 = R(g);
    const double gap = (U(g) - 0.1) * 1e-6;
    const Eigen::Vector3d l12 = (r1 + r2 + gap) * random_unit(g);
    Meniscus m;
    const CapillaryResult res = capillary_pair(p, r1, r2, gap, gap <= 0, m);
    ASSERT_EQ(res.status, CapillaryStatus::bridge);
    const Eigen::Vector3d f1 = res.force_n * l12.normalized();  // attraction toward 2
    acc.add(dem::ForceType::kCapillary, -f1 * l12.transpose());
    ASSERT_EQ(ws.add_pair(r1, r2, l12), tables::LookupStatus::bridge);
  }
  const double v = 1e-9;
  const Eigen::Matrix3d want = acc.stress_pa(dem::ForceType::kCapillary, v);
  EXPECT_LT((ws.report(v).sigma_cap_forces_pa - want).norm(), 1e-12 * want.norm());
  EXPECT_LT(dem::mean_stress_pa(want), 0);  // attraction is tensile
}

TEST(WetStress, EmptyAndInvalid) {
  WetStress ws(capillary::test::params());
  const CapillaryStressReport r = ws.report(1.0);
  EXPECT_EQ(r.menisci, 0u);
  EXPECT_EQ(r.p_cap_pa, 0.0);
  EXPECT_EQ(r.eta_cap, 0.0);
  EXPECT_THROW(ws.report(0.0), std::invalid_argument);
  tables::BridgeValues none;
  EXPECT_FALSE(ws.add(0.02e-3, 0.02e-3, Eigen::Vector3d(0, 0, 4e-5), none));
  // Beyond rupture: nothing added, the status says why.
  EXPECT_EQ(ws.add_pair(0.02e-3, 0.02e-3, Eigen::Vector3d(0, 0, 1e-4)), tables::LookupStatus::no_bridge);
  EXPECT_EQ(ws.add_pair(0.02e-3, 0.2e-3, Eigen::Vector3d(0, 0, 2.2e-4)), tables::LookupStatus::out_of_domain);
  EXPECT_EQ(ws.menisci(), 0u);
  ws.add_pair(0.02e-3, 0.02e-3, Eigen::Vector3d(0, 0, 4e-5));
  EXPECT_EQ(ws.menisci(), 1u);
  ws.clear();
  EXPECT_EQ(ws.menisci(), 0u);
  EXPECT_EQ(ws.eq17_times_volume().norm(), 0.0);
}

}  // namespace
}  // namespace pendular::wet
