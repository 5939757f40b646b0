// Verlet pair list over periodic images, built with linked cells (bins in reduced coordinates of
// the possibly sheared cell). Half list: each pair once, with the image shift of its second
// particle. Rebuilt when displacements (fluctuation plus cell deformation) may exceed the skin.
// Per-pair state survives rebuilds, matched by (particle ids, image shift).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "dem/packed_pair.h"
#include "dem/pair_state.h"
#include "dem/particles.h"
#include "dem/periodic_cell.h"

namespace pendular::dem {

struct Pair {
  std::uint32_t i, j;   // particle indices, i < j or (i == j and a non-zero shift)
  std::uint32_t image;  // shift code (sx+1)*9 + (sy+1)*3 + (sz+1), s in {-1,0,1}
};

inline std::array<int, 3> image_shift(std::uint32_t code) {
  return {static_cast<int>(code / 9) - 1, static_cast<int>((code / 3) % 3) - 1, static_cast<int>(code % 3) - 1};
}

struct NeighborSettings {
  double skin_m = 0.0;  // 0: chosen by the scene from the radii
  // Interaction reach beyond contact, as a fraction of the larger radius of the pair (0 for the dry
  // law; about 0.4 for capillary bridges). Per scene.
  double range_factor = 0.0;
  bool sort_particles = true;  // reorder particles in bin order at each rebuild (cache locality)
  // Keep PairList::meniscus (set by a wet scene): a per-pair capillary::Meniscus carried across rebuilds.
  bool menisci = false;
  // List a pair beyond contact + skin only if it holds a meniscus at the rebuild (the
  // contacts_then_stretched mode, where a pair apart without one cannot form one before the next
  // rebuild: it would have to touch first, and the skin keeps every pair that can touch listed).
  // false: every pair within the cutoff (all_admissible forms menisci at a distance).
  bool range_for_menisci_only = false;
  // Fill PairList::reduced_mass (a law with pair damping: the kernel's lanes then load meff instead
  // of dividing, one of the few divisions per pair).
  bool reduced_mass = false;
  // Keep PairList::rolling (a scene with a rolling model): the rolling springs, carried across
  // rebuilds as the shear springs are.
  bool rolling = false;
};

// Everything a PairList holds that is not derived from its pairs (PairList::state_copy, restore): the
// pairs and their carried state, and the reference of the displacement test. The CSR view, the
// hot-loop copies and the reduced masses are rebuilt from these, exactly as a build makes them.
struct PairListState {
  std::vector<Pair> pairs;
  std::vector<PairState> state;
  std::vector<RollingState> rolling;
  std::vector<capillary::Meniscus> meniscus;
  std::vector<BridgeCache> bridge;
  std::vector<double> ref_x, ref_y, ref_z;
  std::int64_t rebuild_count = 0;
  Eigen::Matrix3d h_ref_inv = Eigen::Matrix3d::Identity();
  double max_cutoff_m = 0.0;
};

class PairList {
 public:
  std::vector<Pair> pairs;
  std::vector<PairState> state;  // parallel to pairs
  // Parallel to pairs if the settings ask for rolling springs, else empty.
  std::vector<RollingState> rolling;
  // Parallel to pairs if the settings ask for menisci (wet scenes), else empty.
  std::vector<capillary::Meniscus> meniscus;
  // Parallel to meniscus (same size), the wet kernel's per-pair lookup cache; reset at rebuild.
  std::vector<BridgeCache> bridge;
  // CSR view: pairs of particle i (as first particle) are [first[i], first[i+1]), sorted by j.
  std::vector<std::uint32_t> first;
  // Hot-loop copy of pairs: j in the low 27 bits, image code in the high 5 (4 bytes per pair).
  std::vector<std::uint32_t> packed;
  // Hot-loop copy of pairs[q].i (the row of pair q), for the kernel's flat pass over pairs.
  std::vector<std::uint32_t> owner;
  // With NeighborSettings::reduced_mass, parallel to pairs: 1 / (1/m_i + 1/m_j), kg, computed at
  // the build exactly as the kernel would (so either gives the same bits); empty otherwise.
  // A Scene refills it after a change through Scene::particles().
  std::vector<double> reduced_mass;
  // Parallel to pairs when the scene's law reads them (filled by the scene after each build or
  // restore with the law's own expressions: law/law.h's PairConsts), empty otherwise: R*, m, and
  // the rolling dashpot's coefficient, kg/s. Derived, so not part of PairListState.
  std::vector<double> reduced_radius;
  std::vector<double> rolling_damping;
  static constexpr std::uint32_t kIndexBits = kPackedIndexBits;
  static constexpr std::uint32_t kIndexMask = kPackedIndexMask;

  // Wraps positions into the cell, optionally sorts particles, rebuilds pairs, carries state.
  // Throws std::runtime_error if the cell is thinner than one list cutoff.
  void rebuild(Particles& p, const PeriodicCell& cell, const NeighborSettings& s, int threads);

  // The pair cutoff used at build: r1 + r2 + range + skin (with range_for_menisci_only, for a pair
  // holding a meniscus; other pairs: r1 + r2 + skin).
  static double list_cutoff(double r1, double r2, const NeighborSettings& s) {
    return r1 + r2 + s.range_factor * (r1 > r2 ? r1 : r2) + s.skin_m;
  }
  // Safe-displacement test: max fluctuation displacement (squared) since the build and the cell
  // deformation since the build must together stay under the skin.
  bool needs_rebuild(double max_fluct_disp2_m2, const PeriodicCell& cell, const NeighborSettings& s) const;
  // M = h h_ref^-1: the affine map since the build (positions are compared with M x_ref).
  Eigen::Matrix3d deformation_since_build(const PeriodicCell& cell) const { return cell.h() * h_ref_inv_; }

  std::vector<double> ref_x, ref_y, ref_z;  // positions at the last build (after wrap and sort)
  std::int64_t rebuild_count = 0;

  // A copy of what the list holds (scene serialization, dem/scene_state.h).
  PairListState state_copy() const;
  // Takes a state back, with the derived views made for `p` and `s` as a build makes them. The
  // state must be consistent (check_scene_state, dem/scene_state.h); no rebuild happens.
  void restore(PairListState st, const Particles& p, const NeighborSettings& s);

 private:
  Eigen::Matrix3d h_ref_inv_ = Eigen::Matrix3d::Identity();
  double max_cutoff_m_ = 0.0;
};

}  // namespace pendular::dem
