#include "dem/scene_state.h"

#include <cmath>
#include <string>

namespace pendular::dem {

namespace {

bool finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

bool finite(const Eigen::Matrix3d& m) { return m.allFinite(); }

bool finite(const V3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

std::string check_scene_state(const SceneState& s) {
  const Particles& p = s.particles;
  const std::size_t n = p.radius.size();
  if (n == 0) return "no particles";
  if (n > PairList::kIndexMask) return "too many particles (" + std::to_string(n) + ")";
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                        &p.tz, &p.inv_mass, &p.inv_inertia})
    if (v->size() != n) return "particle arrays of different lengths";
  if (p.id.size() != n) return "particle ids and radii differ in count";
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                        &p.tz})
    if (!finite(*v)) return "a non-finite particle value";
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.radius[i] > 0 && std::isfinite(p.radius[i]) && p.inv_mass[i] > 0 && std::isfinite(p.inv_mass[i]) &&
          p.inv_inertia[i] > 0 && std::isfinite(p.inv_inertia[i])))
      return "particle " + std::to_string(i) + ": radius, 1/m and 1/I must be finite and > 0";
  if (!finite(s.cell_h) || !(s.cell_h.determinant() > 0)) return "the cell matrix must be finite with volume > 0";
  if (!finite(s.velocity_gradient)) return "a non-finite velocity gradient";
  if (!(std::isfinite(s.timestep_s) && s.timestep_s > 0)) return "the time step must be finite and > 0";
  if (!std::isfinite(s.time_s) || s.steps < 0) return "time and step count must be finite and >= 0";
  if (s.settings.particles_per_chunk < 1) return "particles_per_chunk must be >= 1";
  const NeighborSettings& ns = s.settings.neighbor;
  if (!(std::isfinite(ns.skin_m) && ns.skin_m > 0) || !(std::isfinite(ns.range_factor) && ns.range_factor >= 0))
    return "the neighbour skin must be > 0 and the range factor >= 0";
  const PairListState& l = s.pairs;
  const std::size_t np = l.pairs.size();
  if (l.state.size() != np) return "pair states and pairs differ in count";
  if (l.bridge.size() != l.meniscus.size()) return "menisci and lookup caches differ in count";
  if (ns.menisci ? l.meniscus.size() != np : !l.meniscus.empty())
    return "menisci kept without the neighbour settings asking for them, or the other way round";
  if (ns.rolling ? l.rolling.size() != np : !l.rolling.empty())
    return "rolling springs kept without the neighbour settings asking for them, or the other way round";
  if (l.ref_x.size() != n || l.ref_y.size() != n || l.ref_z.size() != n) return "reference positions of another count";
  if (!finite(l.ref_x) || !finite(l.ref_y) || !finite(l.ref_z) || !finite(l.h_ref_inv) ||
      !(std::isfinite(l.max_cutoff_m) && l.max_cutoff_m > 0) || l.rebuild_count < 1)
    return "a pair list reference that no build makes";
  for (std::size_t q = 0; q < np; ++q) {
    const Pair& pr = l.pairs[q];
    if (pr.i >= n || pr.j >= n || pr.image >= 27 || pr.j < pr.i || (pr.i == pr.j && pr.image == 13))
      return "pair " + std::to_string(q) + ": indices or image out of range";
    if (q > 0 && pr.i < l.pairs[q - 1].i) return "pairs out of row order";
    if (!finite(l.state[q].shear_force_n)) return "pair " + std::to_string(q) + ": a non-finite spring";
    if (!l.rolling.empty() && !finite(l.rolling[q].spring_n)) return "pair " + std::to_string(q) + ": a non-finite rolling spring";
  }
  return {};
}

}  // namespace pendular::dem
