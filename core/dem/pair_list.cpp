#include "dem/pair_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace pendular::dem {

namespace {

// The steps of a rebuild, each a function of what the previous ones made.

// 1. Positions wrapped into [0,1)^3 reduced coordinates (and back into the cell), with the integer
// wrap of each particle (the carried pairs' image shifts change by it).
struct Wrapped {
  std::vector<std::array<int, 3>> wrap;
  std::vector<Eigen::Vector3d> reduced;
};
Wrapped wrap_into_cell(Particles& p, const PeriodicCell& cell) {
  const std::size_t n = p.size();
  const Eigen::Matrix3d& h = cell.h();
  const Eigen::Matrix3d& hi = cell.h_inverse();
  Wrapped w;
  w.wrap.resize(n);
  w.reduced.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d sv = hi * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
    Eigen::Vector3d k(std::floor(sv[0]), std::floor(sv[1]), std::floor(sv[2]));
    sv -= k;
    for (int d = 0; d < 3; ++d) {
      w.wrap[i][d] = static_cast<int>(k[d]);
      if (sv[d] >= 1.0) sv[d] = 0.0;  // rounding at the upper face
      if (sv[d] < 0.0) sv[d] = 0.0;
    }
    w.reduced[i] = sv;
    const Eigen::Vector3d xw = h * sv;
    p.x[i] = xw[0];
    p.y[i] = xw[1];
    p.z[i] = xw[2];
  }
  return w;
}

// 2. The old pairs that carry state (a spring, a meniscus, a rolling spring), matched to the new
// list in step 6.
struct Carried {
  std::vector<Pair> pairs;
  std::vector<PairState> state;
  std::vector<capillary::Meniscus> meniscus;
  std::vector<RollingState> rolling;
  bool menisci = false, has_rolling = false;
};
Carried keep_state(const PairList& pl) {
  Carried c;
  c.menisci = pl.meniscus.size() == pl.pairs.size() && !pl.pairs.empty();
  c.has_rolling = pl.rolling.size() == pl.pairs.size() && !pl.pairs.empty();
  for (std::size_t q = 0; q < pl.pairs.size(); ++q) {
    if (!carries_state(pl.state[q], c.menisci ? &pl.meniscus[q] : nullptr, c.has_rolling ? &pl.rolling[q] : nullptr))
      continue;
    c.pairs.push_back(pl.pairs[q]);
    c.state.push_back(pl.state[q]);
    if (c.menisci) c.meniscus.push_back(pl.meniscus[q]);
    if (c.has_rolling) c.rolling.push_back(pl.rolling[q]);
  }
  return c;
}

// 3. Bins in reduced coordinates, at least one list cutoff wide across every pair of faces: the bin
// of each particle, the bin starts (count) and the particles in bin order (order).
struct Bins {
  int nb[3];
  std::vector<std::uint32_t> bin_of, count, order;
};
Bins bin_particles(const Particles& p, const Wrapped& w, const PeriodicCell& cell, double max_cutoff_m) {
  const std::size_t n = p.size();
  const Eigen::Vector3d widths = cell.perpendicular_widths_m();
  Bins b;
  for (int d = 0; d < 3; ++d) {
    if (widths[d] < max_cutoff_m) {
      throw std::runtime_error("periodic cell thinner than the neighbour cutoff: use more particles");
    }
    b.nb[d] = std::max(1, std::min(1024, static_cast<int>(widths[d] / max_cutoff_m)));
  }
  const std::size_t nbins = static_cast<std::size_t>(b.nb[0]) * b.nb[1] * b.nb[2];
  b.bin_of.resize(n);
  b.count.assign(nbins + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = std::min(b.nb[d] - 1, static_cast<int>(w.reduced[i][d] * b.nb[d]));
    b.bin_of[i] = static_cast<std::uint32_t>((c[2] * b.nb[1] + c[1]) * b.nb[0] + c[0]);
    ++b.count[b.bin_of[i] + 1];
  }
  for (std::size_t k = 0; k < nbins; ++k) b.count[k + 1] += b.count[k];  // now bin starts
  b.order.resize(n);
  std::vector<std::uint32_t> fill(b.count.begin(), b.count.end() - 1);
  for (std::size_t i = 0; i < n; ++i) b.order[fill[b.bin_of[i]]++] = static_cast<std::uint32_t>(i);
  return b;
}

// 4. Particles sorted in bin order (or kept, and the bins indexed indirectly): returns the
// particle index of each bin slot, and each old index's new one.
struct Numbering {
  std::vector<std::uint32_t> members, new_index;
};
Numbering sort_particles(Particles& p, Bins& b, bool sort) {
  const std::size_t n = p.size();
  Numbering num;
  num.members = b.order;
  if (sort) {
    p.permute(b.order);
    std::vector<std::uint32_t> tmp(n);
    for (std::size_t k = 0; k < n; ++k) tmp[k] = b.bin_of[b.order[k]];
    b.bin_of.swap(tmp);
    for (std::size_t k = 0; k < n; ++k) num.members[k] = static_cast<std::uint32_t>(k);
  }
  num.new_index.resize(n);
  for (std::size_t k = 0; k < n; ++k) num.new_index[sort ? b.order[k] : k] = static_cast<std::uint32_t>(k);
  return num;
}

// An old pair in the new numbering: row a, packed partner b | code << kIndexBits, and whether the
// pair was flipped (its shear force then changes sign). false: the pair is more than one image
// apart now (it cannot be listed).
bool renumber(const Pair& op, const Wrapped& w, const Numbering& num, std::uint32_t& a, std::uint32_t& want,
              bool& flipped) {
  const auto sh = image_shift(op.image);
  int sv[3];
  for (int d = 0; d < 3; ++d) sv[d] = sh[d] + w.wrap[op.j][d] - w.wrap[op.i][d];
  a = num.new_index[op.i];
  std::uint32_t b = num.new_index[op.j];
  const bool positive = sv[0] > 0 || (sv[0] == 0 && (sv[1] > 0 || (sv[1] == 0 && sv[2] > 0)));
  flipped = a > b || (a == b && !positive);
  if (flipped) {
    std::swap(a, b);
    for (int& v : sv) v = -v;
  }
  if (std::abs(sv[0]) > 1 || std::abs(sv[1]) > 1 || std::abs(sv[2]) > 1) return false;
  const std::uint32_t code = static_cast<std::uint32_t>((sv[0] + 1) * 9 + (sv[1] + 1) * 3 + (sv[2] + 1));
  want = b | (code << PairList::kIndexBits);
  return true;
}

// range_for_menisci_only: the pairs holding a meniscus, as sorted keys a << 32 | packed.
std::vector<std::uint64_t> meniscus_keys(const Carried& c, const Wrapped& w, const Numbering& num) {
  std::vector<std::uint64_t> keys;
  for (std::size_t q = 0; q < c.pairs.size(); ++q) {
    std::uint32_t a, want;
    bool flipped;
    if (c.meniscus[q].present && renumber(c.pairs[q], w, num, a, want, flipped))
      keys.push_back((static_cast<std::uint64_t>(a) << 32) | want);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// 5. Pairs: each particle scans the 27 neighbour bins; (bin, shift) combinations are distinct even
// when a direction has fewer than 3 bins, so no image is visited twice. Rows come out in particle
// order, whatever the thread count (each thread's range, concatenated in order).
std::vector<Pair> find_pairs(const Particles& p, const PeriodicCell& cell, const Bins& b, const Numbering& num,
                             const NeighborSettings& s, const std::vector<std::uint64_t>& keys, int threads) {
  const std::size_t n = p.size();
  const Eigen::Matrix3d& h = cell.h();
  const bool menisci_only = s.range_for_menisci_only && s.range_factor > 0.0;
  NeighborSettings near = s;  // the cutoff of a pair without a meniscus
  if (menisci_only) near.range_factor = 0.0;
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
    const int* nb = b.nb;
    for (std::size_t i = lo; i < hi_i; ++i) {
      const std::uint32_t bi = b.bin_of[i];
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
                s.sort_particles ? std::max(b.count[bin], static_cast<std::uint32_t>(i)) : b.count[bin];
            for (std::uint32_t slot = first_slot; slot < b.count[bin + 1]; ++slot) {
              const std::uint32_t j = num.members[slot];
              if (j < i) continue;
              if (j == i && (zero_shift || !positive_shift)) continue;
              const double dx = p.x[j] + sv[0] - xi, dy = p.y[j] + sv[1] - yi, dz = p.z[j] + sv[2] - zi;
              const double r2 = dx * dx + dy * dy + dz * dz;
              const double c = PairList::list_cutoff(ri, p.radius[j], near);
              bool take = r2 < c * c;
              if (!take && menisci_only && !keys.empty()) {
                const double ce = PairList::list_cutoff(ri, p.radius[j], s);
                take = r2 < ce * ce && std::binary_search(keys.begin(), keys.end(),
                                                          (static_cast<std::uint64_t>(i) << 32) | j |
                                                              (code << PairList::kIndexBits));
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
        std::size_t k = a;
        while (k > row_start && (out[k - 1].j > v.j || (out[k - 1].j == v.j && out[k - 1].image > v.image))) {
          out[k] = out[k - 1];
          --k;
        }
        out[k] = v;
      }
    }
  }
  std::vector<Pair> pairs;
  for (auto& f : found) pairs.insert(pairs.end(), f.begin(), f.end());
  return pairs;
}

// 5 (continued). The CSR view and the hot-loop copies of the pairs.
void index_pairs(PairList& pl, const Particles& p, const NeighborSettings& s) {
  const std::vector<Pair>& pairs = pl.pairs;
  std::vector<std::uint32_t>& first = pl.first;
  const std::size_t n = p.size();
  first.assign(n + 1, 0);
  for (const Pair& pr : pairs) ++first[pr.i + 1];
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  pl.packed.resize(pairs.size());
  pl.owner.resize(pairs.size());
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    pl.packed[q] = pairs[q].j | (pairs[q].image << PairList::kIndexBits);
    pl.owner[q] = pairs[q].i;
  }
  if (s.reduced_mass) {
    pl.reduced_mass.resize(pairs.size());
    for (std::size_t q = 0; q < pairs.size(); ++q)
      pl.reduced_mass[q] = 1.0 / (p.inv_mass[pairs[q].i] + p.inv_mass[pairs[q].j]);
  } else {
    pl.reduced_mass.clear();
  }
}

// 6. Carry state: each old pair mapped to new indices (permutation) and its new image shift (the
// wraps of step 1), oriented as the new list is, and found in its short CSR row.
void carry_state(PairList& pl, const Carried& old, const Wrapped& w, const Numbering& num, const NeighborSettings& s,
                 int threads) {
  const std::vector<Pair>& pairs = pl.pairs;
  const std::vector<std::uint32_t>& first = pl.first;
  const std::vector<std::uint32_t>& packed = pl.packed;
  std::vector<PairState>& state = pl.state;
  std::vector<RollingState>& rolling = pl.rolling;
  std::vector<capillary::Meniscus>& meniscus = pl.meniscus;
  std::vector<BridgeCache>& bridge = pl.bridge;
  state.assign(pairs.size(), PairState{});
  if (s.rolling) {
    rolling.assign(pairs.size(), RollingState{});
  } else {
    rolling.clear();
  }
  if (s.menisci) {
    meniscus.assign(pairs.size(), capillary::Meniscus{});
    bridge.assign(pairs.size(), BridgeCache{});
  } else {
    meniscus.clear();
    bridge.clear();
  }
  const bool carry_menisci = s.menisci && old.menisci;
  const bool carry_rolling = s.rolling && old.has_rolling;
  const std::size_t nold = old.pairs.size();
  const int nt = std::max(1, threads);
#pragma omp parallel for num_threads(nt) schedule(static)
  for (std::size_t q = 0; q < nold; ++q) {
    std::uint32_t a, want;
    bool flipped;
    if (!renumber(old.pairs[q], w, num, a, want, flipped)) continue;  // far apart now
    PairState st = old.state[q];
    if (flipped) st.shear_force_n = -1.0 * st.shear_force_n;
    for (std::uint32_t r = first[a]; r < first[a + 1]; ++r) {
      if (packed[r] == want) {
        state[r] = st;
        // Orientation-free: delta1 is on the smaller sphere (equal radii: equal angles).
        if (carry_menisci) meniscus[r] = old.meniscus[q];
        if (carry_rolling) rolling[r] = old.rolling[q];  // no sign change on a flip (pair_state.h)
        break;
      }
    }
  }
}

}  // namespace

// Wraps, keeps what carries state, bins, sorts, finds the pairs and indexes them, carries the state
// over, and keeps the reference for the displacement test.
void PairList::rebuild(Particles& p, const PeriodicCell& cell, const NeighborSettings& s, int threads) {
  if (p.size() > kIndexMask) throw std::runtime_error("too many particles for the packed pair list");
  const Wrapped w = wrap_into_cell(p, cell);                                 // 1
  const Carried old = keep_state(*this);                                     // 2
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  max_cutoff_m_ = list_cutoff(rmax, rmax, s);
  Bins bins = bin_particles(p, w, cell, max_cutoff_m_);                      // 3
  const Numbering num = sort_particles(p, bins, s.sort_particles);           // 4
  const bool menisci_only = s.range_for_menisci_only && s.range_factor > 0.0;
  const std::vector<std::uint64_t> keys =
      menisci_only && old.menisci ? meniscus_keys(old, w, num) : std::vector<std::uint64_t>{};
  pairs = find_pairs(p, cell, bins, num, s, keys, threads);                  // 5
  index_pairs(*this, p, s);
  carry_state(*this, old, w, num, s, threads);                               // 6
  ref_x = p.x;                                                               // 7
  ref_y = p.y;
  ref_z = p.z;
  h_ref_inv_ = cell.h_inverse();
  ++rebuild_count;
}

PairListState PairList::state_copy() const {
  PairListState st;
  st.pairs = pairs;
  st.state = state;
  st.rolling = rolling;
  st.meniscus = meniscus;
  st.bridge = bridge;
  st.ref_x = ref_x;
  st.ref_y = ref_y;
  st.ref_z = ref_z;
  st.rebuild_count = rebuild_count;
  st.h_ref_inv = h_ref_inv_;
  st.max_cutoff_m = max_cutoff_m_;
  return st;
}

void PairList::restore(PairListState st, const Particles& p, const NeighborSettings& s) {
  pairs = std::move(st.pairs);
  state = std::move(st.state);
  rolling = std::move(st.rolling);
  meniscus = std::move(st.meniscus);
  bridge = std::move(st.bridge);
  ref_x = std::move(st.ref_x);
  ref_y = std::move(st.ref_y);
  ref_z = std::move(st.ref_z);
  rebuild_count = st.rebuild_count;
  h_ref_inv_ = st.h_ref_inv;
  max_cutoff_m_ = st.max_cutoff_m;
  index_pairs(*this, p, s);
}

bool PairList::needs_rebuild(double max_fluct_disp2_m2, const PeriodicCell& cell, const NeighborSettings& s) const {
  const double e = (deformation_since_build(cell) - Eigen::Matrix3d::Identity()).norm();
  return 2.0 * std::sqrt(max_fluct_disp2_m2) + e * max_cutoff_m_ >= s.skin_m;
}

}  // namespace pendular::dem
