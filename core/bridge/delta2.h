// delta2 from Eq. (6): the force constant C must be the same at both contact lines.
//
// At the large sphere's contact line zeta = sin(delta2) and the slope mirrors the left one,
// zeta_f' = +1/tan(delta2 + theta), so zeta/sqrt(1+zeta'^2) = sin(delta2) sin(delta2+theta) and
//   G(delta2) = sin(delta2) sin(delta2 + theta) + (u*/2) sin^2(delta2) = C.
// G is increasing on (0, 90deg - theta] and, for theta > 0, has a maximum in (90 - theta, 90]
// (G' = sin(2 delta2 + theta) + (u*/2) sin(2 delta2) changes sign there), so G = C can have 0, 1
// or 2 roots in (0, 90deg].
//
// Which root is physical: with u* >= 0 the profile is convex (Eq. 5: zeta'' > 0), it leaves the
// small sphere with slope -1/tan(delta1 + theta) <= 0, goes through its neck and then rises.
// A root with delta2 + theta > 90deg needs a falling profile at the large sphere (zeta_f' < 0), i.e.
// zeta_f = sin(delta2) below zeta0 = sin(delta1)/r on the falling part; but delta2 > 90 - theta >=
// delta1 makes sin(delta2) > sin(delta1) >= sin(delta1)/r. So the profile never reaches such a root:
// the physical root is the unique one in (0, 90deg - theta]. For valid delta1 one exists, because
// C <= G(90deg - theta) = cos(theta) + (u*/2) cos^2(theta) (equality only for r = 1, delta1 = 90 - theta).
#pragma once

#include <array>

namespace pendular::bridge {

// C of Eq. (6) from the left contact line (= F*, Eq. 9). Domain: r >= 1, theta, delta1 in radians,
// 0 < delta1 + theta <= pi/2, u* >= 0. Error: a few ulp (sum of two non-negative terms).
double force_constant(double r, double theta_rad, double ustar, double delta1_rad) noexcept;

// G(delta2) - C, the residual of Eq. (6) at the large sphere's contact line.
double delta2_residual(double delta2_rad, double theta_rad, double ustar, double c) noexcept;

// All roots of G(delta2) = C in (0, pi/2], ascending, and which one is physical (-1 if none).
struct Delta2Roots {
  int count = 0;
  std::array<double, 2> roots_rad{0.0, 0.0};
  int physical = -1;  // index into roots_rad of the root with delta2 + theta <= pi/2
};
// Domain: theta in [0, pi/2), u* >= 0, c > 0. Bounded: <= 3 x 200 bisection steps.
// Error: roots to ~1 ulp of the residual / |G'| (ill-conditioned only where G' -> 0).
Delta2Roots delta2_roots(double theta_rad, double ustar, double c) noexcept;

// The physical delta2 (in (0, pi/2 - theta]): closed form from the quadratic in sin^2(delta2)
// (see delta2.cpp), polished by safeguarded Newton on the monotone branch (<= 100 steps, bracket kept).
// Returns a negative value if C > G(pi/2 - theta) beyond rounding (no physical root).
// Domain as delta2_roots. Error: relative ~10 ulp except near delta2 = pi/2 with theta = 0,
// where G'(delta2) -> 0 and the error is ~sqrt(ulp(C)) (inherent conditioning).
double delta2_physical(double theta_rad, double ustar, double c) noexcept;

}  // namespace pendular::bridge
