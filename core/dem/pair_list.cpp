#include "dem/pair_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace pendular::dem {


void PairList::rebuild(Particles& p, const PeriodicCell& cell, const NeighborSettings& s, int threads) {
  const std::size_t n = p.size();
  if (n > kIndexMask) throw std::runtime_error("too many particles for the packed pair list");
  const Eigen::Matrix3d& h = cell.h();
  const Eigen::Matrix3d& hi = cell.h_inverse();

  // 1. Wrap into [0,1)^3 reduced coordinates, remembering the integer wrap of each particle.
  std::vector<std::array<int, 3>> wrap(n);
  std::vector<Eigen::Vector3d> reduced(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d sv = hi * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
    Eigen::Vector3d k(std::floor(sv[0]), std::floor(sv[1]), std::floor(sv[2]));
    sv -= k;
    for (int d = 0; d < 3; ++d) {
      wrap[i][d] = static_cast<int>(k[d]);
      if (sv[d] >= 1.0) sv[d] = 0.0;  // rounding at the upper face
      if (sv[d] < 0.0) sv[d] = 0.0;
    }
    reduced[i] = sv;
    const Eigen::Vector3d xw = h * sv;
    p.x[i] = xw[0];
    p.y[i] = xw[1];
    p.z[i] = xw[2];
  }

  // 2. Keep the old pairs that carry state; they are matched to the new list in step 6.
  std::vector<Pair> old_pairs;
  std::vector<PairState> old_state;
  std::vector<capillary::Meniscus> old_meniscus;
  std::vector<RollingState> old_rolling;
  const bool had_menisci = meniscus.size() == pairs.size() && !pairs.empty();
  const bool had_rolling = rolling.size() == pairs.size() && !pairs.empty();
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    if (!carries_state(state[q], had_menisci ? &meniscus[q] : nullptr, had_rolling ? &rolling[q] : nullptr)) continue;
    old_pairs.push_back(pairs[q]);
    old_state.push_back(state[q]);
    if (had_menisci) old_meniscus.push_back(meniscus[q]);
    if (had_rolling) old_rolling.push_back(rolling[q]);
  }

  // 3. Bins: at least one list cutoff wide across every pair of faces.
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  max_cutoff_m_ = list_cutoff(rmax, rmax, s);
  const Eigen::Vector3d widths = cell.perpendicular_widths_m();
  int nb[3];
  for (int d = 0; d < 3; ++d) {
    if (widths[d] < max_cutoff_m_) {
      throw std::runtime_error("periodic cell thinner than the neighbour cutoff: use more particles");
    }
    nb[d] = std::max(1, std::min(1024, static_cast<int>(widths[d] / max_cutoff_m_)));
  }
  const std::size_t nbins = static_cast<std::size_t>(nb[0]) * nb[1] * nb[2];
  std::vector<std::uint32_t> bin_of(n);
  std::vector<std::uint32_t> count(nbins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int b[3];
    for (int d = 0; d < 3; ++d) b[d] = std::min(nb[d] - 1, static_cast<int>(reduced[i][d] * nb[d]));
    bin_of[i] = static_cast<std::uint32_t>((b[2] * nb[1] + b[1]) * nb[0] + b[0]);
    ++count[bin_of[i] + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b) count[b + 1] += count[b];  // now bin starts
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[bin_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  // 4. Sort particles in bin order (or keep order and index bins indirectly).
  std::vector<std::uint32_t> members = order;  // particle index per bin slot
  if (s.sort_particles) {
    p.permute(order);
    std::vector<std::uint32_t> tmp(n);
    for (std::size_t k = 0; k < n; ++k) tmp[k] = bin_of[order[k]];
    bin_of.swap(tmp);
    for (std::size_t k = 0; k < n; ++k) members[k] = static_cast<std::uint32_t>(k);
  }

  // Old pairs in the new numbering: row a, packed partner b | code << kIndexBits, and whether the
  // pair was flipped (its shear force then changes sign). false: the pair is more than one image
  // apart now (it cannot be listed).
  std::vector<std::uint32_t> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[s.sort_particles ? order[k] : k] = static_cast<std::uint32_t>(k);
  const auto renumber = [&](const Pair& op, std::uint32_t& a, std::uint32_t& want, bool& flipped) {
    const auto sh = image_shift(op.image);
    int sv[3];
    for (int d = 0; d < 3; ++d) sv[d] = sh[d] + wrap[op.j][d] - wrap[op.i][d];
    a = new_index[op.i];
    std::uint32_t b = new_index[op.j];
    const bool positive = sv[0] > 0 || (sv[0] == 0 && (sv[1] > 0 || (sv[1] == 0 && sv[2] > 0)));
    flipped = a > b || (a == b && !positive);
    if (flipped) {
      std::swap(a, b);
      for (int& v : sv) v = -v;
    }
    if (std::abs(sv[0]) > 1 || std::abs(sv[1]) > 1 || std::abs(sv[2]) > 1) return false;
    const std::uint32_t code = static_cast<std::uint32_t>((sv[0] + 1) * 9 + (sv[1] + 1) * 3 + (sv[2] + 1));
    want = b | (code << kIndexBits);
    return true;
  };
  // range_for_menisci_only: the pairs holding a meniscus, as sorted keys a << 32 | packed.
  std::vector<std::uint64_t> meniscus_keys;
  const bool menisci_only = s.range_for_menisci_only && s.range_factor > 0.0;
  if (menisci_only && had_menisci) {
    for (std::size_t q = 0; q < old_pairs.size(); ++q) {
      std::uint32_t a, want;
      bool flipped;
      if (old_meniscus[q].present && renumber(old_pairs[q], a, want, flipped))
        meniscus_keys.push_back((static_cast<std::uint64_t>(a) << 32) | want);
    }
    std::sort(meniscus_keys.begin(), meniscus_keys.end());
  }
  NeighborSettings near = s;  // the cutoff of a pair without a meniscus
  if (menisci_only) near.range_factor = 0.0;

  // 5. Pairs: each particle scans the 27 neighbour bins; (bin, shift) combinations are distinct
  // even when a direction has fewer than 3 bins, so no image is visited twice.
  const int nt = std::max(1, threads);
  std::vector<std::vector<Pair>> found(nt);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = n * t / nt, hi_i = n * (t + 1) / nt;
    std::vector<Pair>& out = found[t];
    out.reserve((hi_i - lo) * 8);
    Eigen::Vector3d shift_vec[27];
    for (std::uint32_t c = 0; c < 27; ++c) {
      const auto sh = image_shift(c);
      shift_vec[c] = h * Eigen::Vector3d(sh[0], sh[1], sh[2]);
    }
    for (std::size_t i = lo; i < hi_i; ++i) {
      const std::uint32_t bi = bin_of[i];
      const int b0 = static_cast<int>(bi % nb[0]), b1 = static_cast<int>((bi / nb[0]) % nb[1]),
                b2 = static_cast<int>(bi / (nb[0] * nb[1]));
      const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
      const std::size_t row_start = out.size();
      for (int o2 = -1; o2 <= 1; ++o2) {
        int c2 = b2 + o2, s2 = 0;
        if (c2 < 0) { c2 += nb[2]; s2 = -1; } else if (c2 >= nb[2]) { c2 -= nb[2]; s2 = 1; }
        for (int o1 = -1; o1 <= 1; ++o1) {
          int c1 = b1 + o1, s1 = 0;
          if (c1 < 0) { c1 += nb[1]; s1 = -1; } else if (c1 >= nb[1]) { c1 -= nb[1]; s1 = 1; }
          for (int o0 = -1; o0 <= 1; ++o0) {
            int c0 = b0 + o0, s0 = 0;
            if (c0 < 0) { c0 += nb[0]; s0 = -1; } else if (c0 >= nb[0]) { c0 -= nb[0]; s0 = 1; }
            const std::uint32_t code = static_cast<std::uint32_t>((s0 + 1) * 9 + (s1 + 1) * 3 + (s2 + 1));
            const bool zero_shift = code == 13;
            const bool positive_shift = s0 > 0 || (s0 == 0 && (s1 > 0 || (s1 == 0 && s2 > 0)));
            const Eigen::Vector3d& sv = shift_vec[code];
            const std::size_t bin = static_cast<std::size_t>((c2 * nb[1] + c1) * nb[0] + c0);
            // Sorted particles are their own slots (j == slot): the slots below i hold only j < i,
            // which this half list never pairs with i, so the scan starts at i.
            const std::uint32_t first_slot =
                s.sort_particles ? std::max(count[bin], static_cast<std::uint32_t>(i)) : count[bin];
            for (std::uint32_t slot = first_slot; slot < count[bin + 1]; ++slot) {
              const std::uint32_t j = members[slot];
              if (j < i) continue;
              if (j == i && (zero_shift || !positive_shift)) continue;
              const double dx = p.x[j] + sv[0] - xi, dy = p.y[j] + sv[1] - yi, dz = p.z[j] + sv[2] - zi;
              const double r2 = dx * dx + dy * dy + dz * dz;
              const double c = list_cutoff(ri, p.radius[j], near);
              bool take = r2 < c * c;
              if (!take && menisci_only && !meniscus_keys.empty()) {
                const double ce = list_cutoff(ri, p.radius[j], s);
                take = r2 < ce * ce && std::binary_search(meniscus_keys.begin(), meniscus_keys.end(),
                                                          (static_cast<std::uint64_t>(i) << 32) | j | (code << kIndexBits));
              }
              if (take) out.push_back({static_cast<std::uint32_t>(i), j, code});
            }
          }
        }
      }
      // Bin scan order is not sorted by j: sort this particle's short run (insertion sort) so the
      // force loop streams partners in index order.
      for (std::size_t a = row_start + 1; a < out.size(); ++a) {
        const Pair v = out[a];
        std::size_t b = a;
        while (b > row_start && (out[b - 1].j > v.j || (out[b - 1].j == v.j && out[b - 1].image > v.image))) {
          out[b] = out[b - 1];
          --b;
        }
        out[b] = v;
      }
    }
  }
  pairs.clear();
  for (auto& f : found) pairs.insert(pairs.end(), f.begin(), f.end());
  first.assign(n + 1, 0);
  for (const Pair& pr : pairs) ++first[pr.i + 1];
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  packed.resize(pairs.size());
  owner.resize(pairs.size());
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    packed[q] = pairs[q].j | (pairs[q].image << kIndexBits);
    owner[q] = pairs[q].i;
  }
  if (s.reduced_mass) {
    reduced_mass.resize(pairs.size());
    for (std::size_t q = 0; q < pairs.size(); ++q)
      reduced_mass[q] = 1.0 / (p.inv_mass[pairs[q].i] + p.inv_mass[pairs[q].j]);
  } else {
    reduced_mass.clear();
  }

  // 6. Carry state: map each old pair to new indices (permutation) and its new image shift (the
  // wraps of step 1), orient it as the new list does, and find it in its short CSR row.
  state.assign(pairs.size(), PairState{});
  if (s.rolling) {
    rolling.assign(pairs.size(), RollingState{});
  } else {
    rolling.clear();
  }
  const bool carry_rolling = s.rolling && had_rolling;
  if (s.menisci) {
    meniscus.assign(pairs.size(), capillary::Meniscus{});
    bridge.assign(pairs.size(), BridgeCache{});
  } else {
    meniscus.clear();
    bridge.clear();
  }
  const bool carry_menisci = s.menisci && had_menisci;
  const std::size_t nold = old_pairs.size();
#pragma omp parallel for num_threads(nt) schedule(static)
  for (std::size_t q = 0; q < nold; ++q) {
    std::uint32_t a, want;
    bool flipped;
    if (!renumber(old_pairs[q], a, want, flipped)) continue;  // far apart now
    PairState st = old_state[q];
    if (flipped) st.shear_force_n = -1.0 * st.shear_force_n;
    for (std::uint32_t r = first[a]; r < first[a + 1]; ++r) {
      if (packed[r] == want) {
        state[r] = st;
        // Orientation-free: delta1 is on the smaller sphere (equal radii: equal angles).
        if (carry_menisci) meniscus[r] = old_meniscus[q];
        if (carry_rolling) rolling[r] = old_rolling[q];  // no sign change on a flip (pair_state.h)
        break;
      }
    }
  }

  // 7. Reference for the displacement test.
  ref_x = p.x;
  ref_y = p.y;
  ref_z = p.z;
  h_ref_inv_ = hi;
  ++rebuild_count;
}

bool PairList::needs_rebuild(double max_fluct_disp2_m2, const PeriodicCell& cell, const NeighborSettings& s) const {
  const double e = (deformation_since_build(cell) - Eigen::Matrix3d::Identity()).norm();
  return 2.0 * std::sqrt(max_fluct_disp2_m2) + e * max_cutoff_m_ >= s.skin_m;
}

}  // namespace pendular::dem
