// Geometry of one interaction (Yade's IGeom role): normal, overlap and the relative velocity at the
// contact point, from the branch vector and both spheres' kinematics. Lanes of T (dem/lanes.h).
#pragma once

#include "dem/lanes.h"

namespace pendular::dem::detail {
namespace {

// The reduced radius R* = R1 R2 / (R1 + R2), m. One expression: the pair list's cache
// (PairList::reduced_radius) and the kernels compute it alike.
template <class T>
inline T reduced_radius(T r1, T r2) {
  return r1 * r2 / (r1 + r2);
}

template <class T>
struct Contact {
  V3T<T> normal;            // unit, from sphere 1 towards sphere 2
  T overlap;                // r1 + r2 - distance (> 0 in contact), m
  V3T<T> relative_velocity; // of 2 relative to 1 at the contact point, m/s
  T normal_velocity;        // relative_velocity . normal (> 0 separating)
  T r1, r2;                 // m
  V3T<T> w1, w2;            // angular velocities, rad/s (the rolling model reads them)
  // Lanes whose result the caller keeps (the lanes compute pairs apart too, then discard them):
  // the sliders' caps branch on these lanes only. Always true for a scalar.
  MaskOf<T> live = Lanes<T>::mask_all(true);
};

// branch = x2 (its periodic image) - x1, distance = |branch|; dv = v2 - v1 (fluctuations);
// affine = L * branch. Everything that does not need 1/distance is formed from the raw branch so
// that it runs beside the square root and the division (the pair loop is latency-bound).
template <class T>
inline Contact<T> make_contact(V3T<T> branch, T distance, T r1, T r2, V3T<T> dv, V3T<T> affine, V3T<T> w1,
                               V3T<T> w2) {
  Contact<T> g;
  const V3T<T> translational = dv + affine;
  const T along = dot(translational, branch);  // spins add nothing along the normal
  const V3T<T> spin = cross(r1 * w1 + r2 * w2, branch);
  const T inv = 1.0 / distance;
  g.normal = inv * branch;
  g.overlap = r1 + r2 - distance;
  g.r1 = r1;
  g.r2 = r2;
  // Contact points at r1 n from 1 and -r2 n from 2: spins add (r1 w1 + r2 w2) x n to the slip.
  g.relative_velocity = translational - inv * spin;
  g.normal_velocity = along * inv;
  g.w1 = w1;
  g.w2 = w2;
  return g;
}

}  // namespace
}  // namespace pendular::dem::detail
