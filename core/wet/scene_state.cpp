#include "wet/scene_state.h"

#include <stdexcept>
#include <vector>

#include "capillary/capillary_pair.h"
#include "wet/menisci_overlap.h"
#include "wet/saturation.h"

namespace pendular::wet {

WetSceneState measure_wet(const dem::Scene& scene) {
  const auto& cap = scene.settings().capillary;
  if (!cap || cap->mode == capillary::MeniscusMode::dry) throw std::invalid_argument("measure_wet needs a wet scene");
  const dem::Particles& P = scene.particles();
  const dem::PairList& pl = scene.pair_list();
  const Eigen::Matrix3d& h = scene.cell().h();
  WetStress stress(*cap);
  std::vector<MeniscusCaps> caps;
  std::size_t without_bridge = 0;
  const bool apart_too = cap->mode == capillary::MeniscusMode::all_admissible;
  for (std::size_t q = 0; q < pl.pairs.size() && q < pl.meniscus.size(); ++q) {
    const capillary::Meniscus& m = pl.meniscus[q];
    const dem::Pair& p = pl.pairs[q];
    const auto s = dem::image_shift(p.image);
    const Eigen::Vector3d l = Eigen::Vector3d(P.x[p.j], P.y[p.j], P.z[p.j]) +
                              h * Eigen::Vector3d(s[0], s[1], s[2]) - Eigen::Vector3d(P.x[p.i], P.y[p.i], P.z[p.i]);
    const double ri = P.radius[p.i], rj = P.radius[p.j];
    if (!m.present) {
      // The step's own question (capillary_pair): does this pair get a bridge? A contact always
      // asks (at d* = 0), a pair apart only in all_admissible.
      const double gap = l.norm() - ri - rj;
      const bool contact = l.squaredNorm() < (ri + rj) * (ri + rj);  // the kernel's contact test
      if (!contact && !apart_too) continue;
      const capillary::PairStar ps = capillary::pair_star(*cap, ri, rj, contact ? 0.0 : gap);
      without_bridge += cap->table->lookup_force(ps.r, ps.ustar, ps.dstar).status ==
                        tables::LookupStatus::no_admissible_bridge;
      continue;
    }
    // The full lookup at the geometry measured (the step keeps only F*): Eq. 17's terms, the
    // volume and the filling angles of the caps, all of this one configuration.
    const capillary::PairStar ps = capillary::pair_star(*cap, ri, rj, l.norm() - ri - rj);
    const tables::BridgeValues v = cap->table->lookup(ps.r, ps.ustar, ps.dstar);
    if (v.status == tables::LookupStatus::out_of_domain)
      throw std::runtime_error(capillary::pair_domain_error(*cap, ri, rj, P.id[p.i], P.id[p.j]));
    if (stress.add(ri, rj, l, v)) caps.push_back(caps_of(p.i, p.j, ri, rj, l, v.delta1_rad, v.delta2_rad));
  }
  WetSceneState out;
  out.pairs_without_bridge = without_bridge;
  const double volume = scene.cell().volume_m3();
  out.stress = stress.report(volume);
  out.menisci = stress.menisci();
  out.saturation = saturation(stress.liquid_volume_m3(), volume, P.total_volume_m3());
  out.overlapping_menisci_fraction = P.size() ? overlapping_menisci_fraction(P.size(), caps) : 0.0;
  return out;
}

}  // namespace pendular::wet
