// Geometry of one interaction (Yade's IGeom role): branch vector, overlap, normal and the relative
// velocity at the contact point. Pure function of the two particles' kinematics.
#pragma once

#include "dem/vec3.h"

namespace pendular::dem {

struct ContactGeometry {
  V3 normal;         // unit, from particle 1 towards particle 2
  double distance_m;
  double overlap_m;  // r1 + r2 - distance (> 0 in contact)
  V3 relative_velocity;  // of 2 relative to 1 at the contact point, m/s
  double normal_velocity;  // relative_velocity . normal (> 0 separating)
  double r1_m, r2_m;
};

// branch = x2 (its periodic image) - x1. dv = v2 - v1 (fluctuations); affine = L * branch.
inline ContactGeometry make_geometry(V3 branch, double distance_m, double r1_m, double r2_m, V3 dv,
                                     V3 affine, V3 w1, V3 w2) {
  ContactGeometry g;
  // Everything that does not need 1/distance is formed from the raw branch vector so that it runs
  // in parallel with the square root and division (the pair loop is latency-bound).
  const V3 translational = dv + affine;
  const double along = dot(translational, branch);  // spins add nothing along the normal
  const V3 spin = cross(r1_m * w1 + r2_m * w2, branch);
  const double inv = 1.0 / distance_m;
  g.normal = inv * branch;
  g.distance_m = distance_m;
  g.overlap_m = r1_m + r2_m - distance_m;
  g.r1_m = r1_m;
  g.r2_m = r2_m;
  // Contact points at r1 n from 1 and -r2 n from 2: spins add (r1 w1 + r2 w2) x n to the slip.
  g.relative_velocity = translational - inv * spin;
  g.normal_velocity = along * inv;
  return g;
}

}  // namespace pendular::dem
