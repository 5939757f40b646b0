// Eq. (17)-(18) meniscus stress terms (meniscus_stress.h): trace vs Eq. (18), the resultant force
// on each sphere vs F* (Eq. 9), closed forms vs quadrature, rotation, limits, and the comparison
// with the force-based (Love-Weber) capillary stress.
#include <gtest/gtest.h>

#include <algorithm>
#include <Eigen/Geometry>  // unitOrthogonal
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "bridge/bridge.h"
#include "bridge/meniscus_stress.h"

using namespace pendular::bridge;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;
// SI values for the dimensional functions: 0.1 mm grain, water-air.
constexpr double kR2 = 1e-4, kGamma = 0.0728;

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Stable bridges of the brief's grid: contact (when it exists) and half the rupture distance.
std::vector<BridgeState> grid_bridges() {
  std::vector<BridgeState> out;
  for (double r : {1.0, 2.0, 5.0})
    for (double th : {0.0, 30.0, 60.0})
      for (double u : {1.0, 100.0, 2000.0}) {
        const AtDistanceResult c = contact(r, th, u);
        if (c.status == Status::ok) out.push_back(c.bridge);
        const RuptureResult rup = rupture(r, th, u);
        if (rup.status != Status::ok) continue;
        const AtDistanceResult a = at_distance(r, th, u, 0.5 * rup.dstar_rupture);
        if (a.status == Status::ok) out.push_back(a.bridge);
      }
  return out;
}

const std::vector<BridgeState>& bridges() {
  static const std::vector<BridgeState> b = grid_bridges();
  return b;
}

std::string label(const BridgeState& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "r=%g theta=%g u*=%g d*=%.6g delta1=%.6gdeg", b.r,
                b.theta_rad / kDeg, b.ustar, b.dstar, b.delta1_deg());
  return buf;
}

// Independent numerical integrals over the actual geometry: sphere of radius R, cap half-angle d
// about the axis sign*e_z. Returns R int n(x)n dS as (xx, zz) by Gauss-Legendre in the polar angle
// and the trapezoidal rule in phi (exact for these trigonometric polynomials).
AxisymmetricTensor cap_nn_quadrature(double R, double d, double sign) {
  const int nphi = 16;
  double xx = 0, zz = 0;
  for (int k = 0; k < nphi; ++k) {
    const double phi = 2 * kPi * k / nphi;
    auto f_xx = [&](double be) {
      const double nx = std::sin(be) * std::cos(phi);
      return nx * nx * R * R * std::sin(be);
    };
    auto f_zz = [&](double be) {
      const double nz = sign * std::cos(be);
      return nz * nz * R * R * std::sin(be);
    };
    xx += boost::math::quadrature::gauss<double, 30>::integrate(f_xx, 0.0, d) * 2 * kPi / nphi;
    zz += boost::math::quadrature::gauss<double, 30>::integrate(f_zz, 0.0, d) * 2 * kPi / nphi;
  }
  return {R * xx, R * zz};
}

// R int_Gamma e(x)n dl with e = the profile's unit tangent at the contact line pointing into the
// meniscus (from profile(): zeta and the tangent angle alpha at the two ends) and n the sphere's
// outward normal at the profile's end point, both built from Cartesian points on the circle.
struct LineQuad {
  AxisymmetricTensor t;
  double fz = 0;  // int e_z dl (for the force)
  double rho = 0;
};
LineQuad line_quadrature(const ProfilePoint& p, double R, double zc, bool small) {
  const int nphi = 64;
  LineQuad q;
  q.rho = p.zeta;
  // Tangent (d rho, d z) = (sin alpha, cos alpha) toward increasing z; into the meniscus from the
  // large sphere's line is toward decreasing z.
  const double s = small ? 1.0 : -1.0;
  const double e_rho = s * std::sin(p.alpha_rad), e_z = s * std::cos(p.alpha_rad);
  double xx = 0, zz = 0, fz = 0;
  for (int k = 0; k < nphi; ++k) {
    const double phi = 2 * kPi * k / nphi, dl = 2 * kPi * p.zeta / nphi;
    const double x = p.zeta * std::cos(phi);
    const double nx = x / R, nz = (p.z - zc) / R;  // outward normal from the centre (0, 0, zc)
    const double ex = e_rho * std::cos(phi);
    xx += ex * nx * dl;
    zz += e_z * nz * dl;
    fz += e_z * dl;
  }
  q.t = {R * xx, R * zz};
  q.fz = fz;
  return q;
}

}  // namespace

TEST(MeniscusStress, GridHasBridges) {
  // Contact does not exist for every (r, theta, u*) (e.g. large theta at small u*); the grid must
  // still cover every r and theta.
  EXPECT_GE(bridges().size(), 40u);
  // Contact bridges come back with d* ~ -1e-16 (root of d* = 0), hence not `physical`.
  for (const auto& b : bridges()) {
    EXPECT_GT(b.vstar, 0) << label(b);
    EXPECT_GT(b.dstar, -1e-14) << label(b);
  }
}

TEST(MeniscusStress, TraceMatchesEq18) {
  double worst = 0;
  for (const BridgeState& b : bridges()) {
    const double uc = b.ustar * kGamma / kR2;
    const Eigen::Matrix3d s =
        meniscus_stress_times_volume(b, kR2, uc, kGamma, Eigen::Vector3d(0.3, -0.4, 0.5));
    const double pchi = p_chi_times_volume(b, kR2, uc), pgam = p_gamma_times_volume(b, kR2, kGamma);
    EXPECT_LT(rel(s.trace() / 3, pchi + pgam), 1e-12) << label(b);
    worst = std::max(worst, rel(s.trace() / 3, pchi + pgam));
    // Each part separately (chi <-> p_chi, xi <-> p_gamma).
    const MeniscusTensors m = meniscus_tensors(b);
    EXPECT_LT(rel(-uc * kR2 * kR2 * kR2 * m.chi_times_volume().trace() / 3, pchi), 1e-12) << label(b);
    EXPECT_LT(rel(-kGamma * kR2 * kR2 * m.xi_times_volume().trace() / 3, pgam), 1e-12) << label(b);
    EXPECT_LT(pchi, 0);  // suction: tensile in the compression-positive convention
    EXPECT_LT(pgam, 0);
  }
  std::printf("%zu bridges: max |tr(sigma V)/3 - (p_chi + p_gamma) V| / |...| = %.2e\n",
              bridges().size(), worst);
}

TEST(MeniscusStress, AxialResultantEqualsForce) {
  for (const BridgeState& b : bridges()) {
    EXPECT_LT(rel(axial_force_on_small_sphere(b), b.fstar), 1e-10) << label(b);
    // The large sphere uses delta2 (the Eq. 6 root), not delta1: a real check of the state.
    EXPECT_LT(rel(axial_force_on_large_sphere(b), -b.fstar), 1e-10) << label(b);
    EXPECT_GT(b.fstar, 0);
  }
}

// The resultant again, from the geometry only: -p n_out with p = -u* (gamma/R2 units) integrated
// numerically over each cap, plus e from the profile's end tangent along the contact line.
TEST(MeniscusStress, AxialResultantFromQuadratureAndProfileSlope) {
  for (const BridgeState& b : bridges()) {
    const auto pr = profile(b.r, b.theta_rad / kDeg, b.ustar, b.delta1_deg(), 3);
    ASSERT_EQ(pr.size(), 3u);
    const double r1 = 1 / b.r;
    const auto cap_fz = [&](double R, double d, double sign) {
      const auto f = [&](double be) { return sign * std::cos(be) * R * R * std::sin(be) * 2 * kPi; };
      return boost::math::quadrature::gauss<double, 30>::integrate(f, 0.0, d);  // int n_z dS
    };
    // Centres: small sphere at z = -R1 cos(delta1); large at z_f + cos(delta2).
    const LineQuad l1 = line_quadrature(pr.front(), r1, -r1 * std::cos(b.delta1_rad), true);
    const LineQuad l2 = line_quadrature(pr.back(), 1.0, b.zf + std::cos(b.delta2_rad), false);
    EXPECT_NEAR(l1.rho, b.contact_radius1, 1e-12 * b.contact_radius1) << label(b);
    EXPECT_NEAR(l2.rho, b.contact_radius2, 1e-10 * b.contact_radius2) << label(b);
    // Force = -p int n dS + gamma int e dl, with p = -u*; divided by 2 pi.
    const double f1 = (b.ustar * cap_fz(r1, b.delta1_rad, +1) + l1.fz) / (2 * kPi);
    const double f2 = (b.ustar * cap_fz(1.0, b.delta2_rad, -1) + l2.fz) / (2 * kPi);
    EXPECT_LT(rel(f1, b.fstar), 1e-10) << label(b);
    EXPECT_LT(rel(f2, -b.fstar), 1e-10) << label(b);
  }
}

TEST(MeniscusStress, ClosedFormsMatchQuadrature) {
  for (const BridgeState& b : bridges()) {
    const MeniscusTensors m = meniscus_tensors(b);
    const double r1 = 1 / b.r;
    const AxisymmetricTensor q1 = cap_nn_quadrature(r1, b.delta1_rad, +1);
    const AxisymmetricTensor q2 = cap_nn_quadrature(1.0, b.delta2_rad, -1);
    EXPECT_LT(rel(m.cap_nn_small.transverse, q1.transverse), 1e-12) << label(b);
    EXPECT_LT(rel(m.cap_nn_small.axial, q1.axial), 1e-12) << label(b);
    EXPECT_LT(rel(m.cap_nn_large.transverse, q2.transverse), 1e-12) << label(b);
    EXPECT_LT(rel(m.cap_nn_large.axial, q2.axial), 1e-12) << label(b);
    const auto pr = profile(b.r, b.theta_rad / kDeg, b.ustar, b.delta1_deg(), 3);
    const LineQuad l1 = line_quadrature(pr.front(), r1, -r1 * std::cos(b.delta1_rad), true);
    const LineQuad l2 = line_quadrature(pr.back(), 1.0, b.zf + std::cos(b.delta2_rad), false);
    // Absolute scale: the transverse line entry ~ cos(delta + theta) can be ~0.
    const double s1 = kPi * r1 * b.contact_radius1, s2 = kPi * b.contact_radius2;
    EXPECT_NEAR(m.line_small.transverse, l1.t.transverse, 1e-10 * s1) << label(b);
    EXPECT_NEAR(m.line_small.axial, l1.t.axial, 1e-10 * s1) << label(b);
    EXPECT_NEAR(m.line_large.transverse, l2.t.transverse, 1e-10 * s2) << label(b);
    EXPECT_NEAR(m.line_large.axial, l2.t.axial, 1e-10 * s2) << label(b);
    // lg projection: trace 2 S*.
    EXPECT_LT(rel(m.lg_projection.trace(), 2 * b.sstar), 1e-12) << label(b);
  }
}

TEST(MeniscusStress, RotationToCellFrame) {
  const BridgeState b = at_distance(2.0, 30.0, 100.0, 0.01).bridge;
  ASSERT_TRUE(b.ok());
  const double uc = b.ustar * kGamma / kR2;
  const AxisymmetricTensor t = (kGamma * kR2 * kR2) * meniscus_stress_times_volume_star(b);
  const Eigen::Matrix3d sx = meniscus_stress_times_volume(b, kR2, uc, kGamma, {2.0, 0, 0});
  const double scale = std::abs(t.axial);
  EXPECT_NEAR(sx(0, 0), t.axial, 1e-14 * scale);
  EXPECT_NEAR(sx(1, 1), t.transverse, 1e-14 * scale);
  EXPECT_NEAR(sx(2, 2), t.transverse, 1e-14 * scale);
  EXPECT_EQ(sx(0, 1), 0.0);
  const Eigen::Vector3d u = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Eigen::Matrix3d so = meniscus_stress_times_volume(b, kR2, uc, kGamma, 7.0 * u);
  EXPECT_NEAR(so.trace(), sx.trace(), 1e-14 * scale);
  EXPECT_NEAR((so - so.transpose()).norm(), 0.0, 1e-15 * scale);
  EXPECT_NEAR(u.dot(so * u), t.axial, 1e-14 * scale);
  // A unit vector perpendicular to the branch sees the transverse value.
  const Eigen::Vector3d w = u.unitOrthogonal();
  EXPECT_NEAR(w.dot(so * w), t.transverse, 1e-14 * scale);
  // Dimensional force term in the same frame: equal to Eq. (17) (the one-bridge identity).
  const Eigen::Matrix3d lw = love_weber_capillary_times_volume(b, kR2, kGamma, 7.0 * u);
  EXPECT_NEAR((lw - so).norm(), 0.0, 1e-12 * scale);
  EXPECT_NEAR(u.dot(lw * u), -2 * kPi * kGamma * kR2 * b.fstar * kR2 * (1 + 1 / b.r + b.dstar),
              1e-14 * scale);
  // Invalid branch or state -> zero, never NaN.
  EXPECT_EQ(meniscus_stress_times_volume(b, kR2, uc, kGamma, Eigen::Vector3d::Zero()).norm(), 0.0);
  EXPECT_EQ(meniscus_stress_times_volume(BridgeState{}, kR2, uc, kGamma, u).norm(), 0.0);
  EXPECT_EQ(meniscus_stress_times_volume(b, -1.0, uc, kGamma, u).norm(), 0.0);
}

// The exact identity of docs/capillary_stress.md: for one bridge in equilibrium the Eq. (17)
// tensor is the Love-Weber force term f_2 (x) l_12 (axial -2 pi F* |l|, transverse 0).
TEST(MeniscusStress, Eq17EqualsForceBasedCapillaryStressForOneBridge) {
  double worst_axial = 0, worst_transverse = 0, worst_arc = 0;
  for (const BridgeState& b : bridges()) {
    const MeniscusTensors m = meniscus_tensors(b);
    const AxisymmetricTensor s = meniscus_stress_times_volume_star(b);
    const AxisymmetricTensor lw = love_weber_capillary_star(b);
    const double biggest = std::max({b.ustar * m.chi_times_volume().axial,
                                     b.ustar * m.chi_times_volume().transverse,
                                     std::abs(m.xi_times_volume().axial),
                                     std::abs(m.xi_times_volume().transverse), std::abs(lw.axial)});
    EXPECT_LT(rel(s.axial, lw.axial), 1e-10) << label(b);
    EXPECT_LT(std::abs(s.transverse), 1e-10 * biggest) << label(b);
    worst_axial = std::max(worst_axial, rel(s.axial, lw.axial));
    worst_transverse = std::max(worst_transverse, std::abs(s.transverse) / biggest);
    // The same with the independent arc-length solver (no Eq. 6, delta2 from the geometric
    // contact-angle event, V, S, pi from the ODE).
    SolveOptions o;
    o.method = Method::arclength;
    o.rel_tol = 1e-13;
    const BridgeState ba = solve_rad(b.r, b.theta_rad, b.ustar, b.delta1_rad, o);
    ASSERT_TRUE(ba.ok()) << label(b);
    const AxisymmetricTensor sa = meniscus_stress_times_volume_star(ba);
    EXPECT_LT(rel(sa.axial, love_weber_capillary_star(ba).axial), 1e-9) << label(b);
    EXPECT_LT(std::abs(sa.transverse), 1e-9 * biggest) << label(b);
    worst_arc = std::max({worst_arc, rel(sa.axial, love_weber_capillary_star(ba).axial),
                          std::abs(sa.transverse) / biggest});
  }
  std::printf("%zu bridges: max |Eq17 zz - LoveWeber zz| / |LoveWeber zz| = %.2e, "
              "max |Eq17 rr| / largest term = %.2e (fast); %.2e (arclength, rel_tol 1e-13)\n",
              bridges().size(), worst_axial, worst_transverse, worst_arc);
}

// Side by side numbers for docs/capillary_stress.md (printed; the assertions are the identity).
// Units gamma R2^2 (stress x volume); zz along the line of centres, rr transverse.
TEST(MeniscusStress, CapillaryStressComparisonTable) {
  std::printf("%-34s %10s %10s %12s %12s %12s %12s %12s %12s %9s %9s\n", "bridge", "F*", "|l|/R2",
              "-u*chiV zz", "-xiV zz", "-u*chiV rr", "-xiV rr", "Eq17 zz", "LoveWeb zz",
              "zz reldif", "Eq17 rr");
  for (auto [r, th, u, f] : {std::tuple{1.0, 0.0, 100.0, 0.0}, {1.0, 30.0, 100.0, 0.5},
                             {2.0, 60.0, 10.0, 0.9}, {5.0, 0.0, 2000.0, 0.0}}) {
    const double d = f * rupture(r, th, u).dstar_rupture;
    const AtDistanceResult a = at_distance(r, th, u, d);
    ASSERT_EQ(a.status, Status::ok) << r << " " << th << " " << u << " " << d;
    const BridgeState& b = a.bridge;
    const MeniscusTensors m = meniscus_tensors(b);
    const AxisymmetricTensor c = -b.ustar * m.chi_times_volume(), x = -1.0 * m.xi_times_volume();
    const AxisymmetricTensor s = meniscus_stress_times_volume_star(b);
    const AxisymmetricTensor lw = love_weber_capillary_star(b);
    char name[64];
    std::snprintf(name, sizeof name, "r=%g th=%g u*=%g d*=%.4g", r, th, u, b.dstar);
    std::printf("%-34s %10.6f %10.6f %12.5e %12.5e %12.5e %12.5e %12.5e %12.5e %9.1e %9.1e\n", name,
                b.fstar, 1 + 1 / b.r + b.dstar, c.axial, x.axial, c.transverse, x.transverse,
                s.axial, lw.axial, rel(s.axial, lw.axial), s.transverse);
    EXPECT_LT(rel(s.axial, lw.axial), 1e-10);
    // Eq. (18) mean value vs one third of the force term's trace.
    const double p18 = (p_chi_times_volume(b, 1.0, b.ustar) + p_gamma_times_volume(b, 1.0, 1.0));
    EXPECT_LT(rel(p18, lw.trace() / 3), 1e-10);
  }
}

TEST(MeniscusStress, ZeroContactAngleLineTermsAreDeviatoric) {
  for (const BridgeState& b : bridges()) {
    if (b.theta_rad != 0) continue;
    const MeniscusTensors m = meniscus_tensors(b);
    for (const auto& [t, R, d] : {std::tuple{m.line_small, 1 / b.r, b.delta1_rad},
                                  std::tuple{m.line_large, 1.0, b.delta2_rad}}) {
      // theta = 0: e is the solid's meridian tangent, e . n = 0, so R int e(x)n dl is traceless,
      // = pi R^2 sin^2 d cos d diag(-1, -1, 2).
      const double k = kPi * R * R * std::sin(d) * std::sin(d) * std::cos(d);
      EXPECT_NEAR(t.trace(), 0.0, 1e-15 * k) << label(b);
      EXPECT_NEAR(t.transverse, -k, 1e-14 * k) << label(b);
      EXPECT_NEAR(t.axial, 2 * k, 1e-14 * k) << label(b);
    }
    // Eq. (18) then has no line term: p_gamma V = -2 gamma S / 3.
    EXPECT_LT(rel(p_gamma_times_volume(b, kR2, kGamma), -2 * kGamma * kR2 * kR2 * b.sstar / 3), 1e-14);
  }
}

// Tiny bridges. (a) delta1 -> 0 on the unstable branch: every term and the force vanish, linearly
// or faster. (b) Contact at growing u*: volume, meniscus and line terms vanish, but the pressure on
// the caps keeps a finite axial term: the contact force tends to Derjaguin's 2 cos(theta)/(1 + r)
// (F = 4 pi gamma R_eff cos theta), and the Eq. (17) axial term to -2 pi F* (1 + 1/r).
TEST(MeniscusStress, TinyBridgeLimits) {
  for (double r : {1.0, 3.0}) {
    for (double th : {0.0, 40.0}) {
      double prev = 0;
      for (double d1 : {1e-2, 1e-3, 1e-4}) {
        const BridgeState b = solve_rad(r, th * kDeg, 10.0, d1);
        ASSERT_TRUE(b.ok());
        const AxisymmetricTensor s = meniscus_stress_times_volume_star(b);
        const double mag = std::abs(s.axial) + std::abs(s.transverse);
        if (prev > 0) {
          EXPECT_LT(mag, 0.2 * prev) << r << " " << th << " " << d1;
        }
        EXPECT_LT(mag, 10 * d1) << r << " " << th << " " << d1;
        prev = mag;
      }
      double prev_gap = 1e300;
      for (double u : {1e2, 1e3, 1e4, 1e5}) {
        const AtDistanceResult c = contact(r, th, u);
        ASSERT_EQ(c.status, Status::ok) << r << " " << th << " " << u;
        const BridgeState& b = c.bridge;
        const MeniscusTensors m = meniscus_tensors(b);
        const double fd = 2 * std::cos(th * kDeg) / (1 + r);
        const double gap = std::abs(b.fstar - fd) / fd;
        EXPECT_LT(gap, prev_gap);
        prev_gap = gap;
        const double axial = meniscus_stress_times_volume_star(b).axial;
        EXPECT_LT(rel(axial, -2 * kPi * b.fstar * (1 + 1 / b.r)), 1e-10);
        // The vanishing parts, relative to the finite axial term.
        const double vanishing = b.ustar * m.vstar + m.lg_projection.trace() +
                                 std::abs(m.line_small.trace()) + std::abs(m.line_large.trace()) +
                                 b.ustar * (m.cap_nn_small.transverse + m.cap_nn_large.transverse);
        std::printf("contact r=%g th=%g u*=%g: F*=%.6f Derjaguin=%.6f Eq17 zz=%.6f "
                    "(vanishing parts)/|zz|=%.2e\n",
                    r, th, u, b.fstar, fd, axial, vanishing / std::abs(axial));
        if (u == 1e5) {
          EXPECT_LT(gap, 0.02) << r << " " << th;
          EXPECT_LT(vanishing, 0.02 * std::abs(axial)) << r << " " << th;
        }
      }
    }
  }
}
