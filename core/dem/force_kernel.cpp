#include "dem/force_kernel.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dem/halo.h"
#include "dem/lanes.h"
#include "dem/law/laws.h"
#include "dem/pair_list.h"
// The inline capillary law (header only); its wet instantiations below exist only with
// PENDULAR_DEM_WET, so a dry-only build never references the table lookup.
#include "capillary/capillary_pair.h"

namespace pendular::dem::detail {

namespace {

// One pair's capillary force on i (towards j); false when the pair holds no bridge, with the first
// out-of-table pair (row order) recorded in sums. Used apart and in contact.
// The law is capillary::capillary_pair; the pair's BridgeCache only skips lookups whose result is
// known bit for bit: a contact whose meniscus already holds the contact bridge (d* = 0 depends
// on (r, u*) only, so the lookup would store the same values and return the same force), and a
// pair apart beyond the table's rupture distance (the lookup would return no_bridge).
// bridges_apart: the mode looks pairs apart up (not contacts_only).
[[gnu::always_inline]] inline bool capillary_force(const capillary::CapillaryParams& cap, bool bridges_apart, std::size_t i,
                                                   std::uint32_t j, double ri, double rj, double dist, double rs,
                                                   const V3& d, bool in_contact, capillary::Meniscus& m, BridgeCache& bc,
                                                   RowSums& sums, V3& fc) {
  double force_n = bc.contact_force_n;
  if (!in_contact || force_n < 0.0) {
    if (!in_contact && bridges_apart) {
      const capillary::PairStar ps = capillary::pair_star(cap, ri, rj, dist - rs);
      if (bc.rupture_dstar < 0.0) bc.rupture_dstar = cap.table->rupture_distance(ps.r, ps.ustar);
      if (bc.rupture_dstar > 0.0 && ps.dstar > bc.rupture_dstar) {  // capillary_pair: no_bridge
        m = capillary::Meniscus{};
        bc.contact_force_n = -1.0;
        return false;
      }
    }
    const capillary::CapillaryResult cr = capillary::capillary_pair(cap, ri, rj, dist - rs, in_contact, m);
    const bool bridge = cr.status == capillary::CapillaryStatus::bridge;
    bc.contact_force_n = in_contact && bridge ? cr.force_n : -1.0;
    if (!bridge) {
      if (cr.status == capillary::CapillaryStatus::out_of_domain && !sums.domain_error) {
        sums.domain_error = true;
        sums.error_i = static_cast<std::uint32_t>(i);
        sums.error_j = j;
      }
      return false;
    }
    force_n = cr.force_n;
  }
  fc = (force_n / dist) * d;
  return true;
}

// A pair's contribution to a particle of a later chunk, into the pair's halo slot (halo.h).
inline void store_slot(double* slots, std::uint32_t slot, double fx, double fy, double fz, double tx, double ty,
                       double tz) {
  double* v = slots + kSlotDoubles * slot;
  v[0] = fx; v[1] = fy; v[2] = fz;
  v[3] = tx; v[4] = ty; v[5] = tz;
}

inline V3T<double> v3t(const V3& v) { return {v.x, v.y, v.z}; }
inline V3 v3(const V3T<double>& v) { return {v.x, v.y, v.z}; }

// The running sums of a measuring step over one chunk's pairs, in pair order. Every path that
// measures (the scalar rows, the blocked kernel's measure_block) continues these same chains with
// the same expressions, so the sums are the same bits whichever path ran which rows; the chunk's
// RowSums receive them once, at the end (add_chain).
struct MeasureChain {
  double s[9] = {};  // sum -f (x) d over contacts, row-major (Love-Weber, contact force)
  double k[3] = {};  // sum kn d_a^4 / |d|^2 (the servo's affine stiffness)
  double fsum = 0.0, energy = 0.0;
  std::int64_t contacts = 0;
  double c[9] = {};  // the same moment of the capillary forces (wet)
  std::int64_t menisci = 0;
};

inline void add_chain(RowSums& sums, const MeasureChain& a, bool wet) {
  for (int c = 0; c < 9; ++c) sums.moment[c] += a.s[c];
  for (int c = 0; c < 3; ++c) sums.stiffness[c] += a.k[c];
  sums.force_sum += a.fsum;
  sums.energy += a.energy;
  sums.contacts += a.contacts;
  if (wet) {
    for (int c = 0; c < 9; ++c) sums.capillary_moment[c] += a.c[c];
    sums.menisci += a.menisci;
  }
}

// The scalar rows: the geometry (law/geometry.h) and the law (law/law.h) with T = double, the same
// templates the SIMD lanes run; a branch on the contact test. kWet: the capillary law on top of Law
// (in.capillary non-null, mode != dry); kWet = false is the dry kernel: every wet statement is behind
// `if constexpr (kWet)`.
template <class Law, bool kMeasure, bool kWet>
[[gnu::always_inline]] inline void rows(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                         std::size_t ihi, std::size_t own_hi, RowSums& sums,
                                         MeasureChain* chain = nullptr) {
  constexpr bool kRolling = Law::RollingModel::kActive;
  const double *x = in.x, *y = in.y, *z = in.z, *vx = in.vx, *vy = in.vy, *vz = in.vz;
  const double *wx = in.wx, *wy = in.wy, *wz = in.wz, *rad = in.radius, *im = in.inv_mass;
  const std::uint32_t* first = in.first;
  const std::uint32_t* packed = in.packed;
  PairState* state = in.state;
  [[maybe_unused]] RollingState* rolling = in.rolling;
  const V3* shift = in.shift;
  const double l00 = in.l[0], l01 = in.l[1], l02 = in.l[2], l10 = in.l[3], l11 = in.l[4], l12 = in.l[5],
               l20 = in.l[6], l21 = in.l[7], l22 = in.l[8];
  const LawParams prm = in.params;
  const double dt = in.dt_s;
  double *fx = out.fx, *fy = out.fy, *fz = out.fz, *tx = out.tx, *ty = out.ty, *tz = out.tz;
  // kMeasure: the chain's sums continued (a local copy, kept in registers, stored back at the end).
  MeasureChain a;
  if constexpr (kMeasure) a = *chain;
  double &s00 = a.s[0], &s01 = a.s[1], &s02 = a.s[2], &s10 = a.s[3], &s11 = a.s[4], &s12 = a.s[5], &s20 = a.s[6],
         &s21 = a.s[7], &s22 = a.s[8];
  double &k0 = a.k[0], &k1 = a.k[1], &k2 = a.k[2], &fsum = a.fsum, &energy = a.energy;
  std::int64_t& contacts = a.contacts;
  [[maybe_unused]] const capillary::CapillaryParams* cap = in.capillary;
  [[maybe_unused]] capillary::Meniscus* menisc = in.meniscus;
  [[maybe_unused]] BridgeCache* bcache = in.bridge;
  [[maybe_unused]] double &c00 = a.c[0], &c01 = a.c[1], &c02 = a.c[2], &c10 = a.c[3], &c11 = a.c[4], &c12 = a.c[5],
                          &c20 = a.c[6], &c21 = a.c[7], &c22 = a.c[8];
  [[maybe_unused]] std::int64_t& menisci = a.menisci;
  // all_admissible looks every listed pair up; the history modes only pairs holding a meniscus.
  [[maybe_unused]] const bool lookup_apart = kWet && cap->mode == capillary::MeniscusMode::all_admissible;
  // Apart pairs are looked up only by the modes that keep (or form) menisci at a distance.
  [[maybe_unused]] const bool bridges_apart = kWet && cap->mode != capillary::MeniscusMode::contacts_only;
  // One pair's capillary force on i (towards j) (capillary_force), with its Love–Weber moment.
  [[maybe_unused]] const auto capillary = [&](std::size_t i, std::uint32_t j, double ri, double rj, double dist,
                                              double rs, const V3& d, bool in_contact, capillary::Meniscus& m,
                                              BridgeCache& bc, V3& fc) [[gnu::always_inline]] {
    if (!capillary_force(*cap, bridges_apart, i, j, ri, rj, dist, rs, d, in_contact, m, bc, sums, fc)) return false;
    if constexpr (kMeasure) {
      c00 -= fc.x * d.x; c01 -= fc.x * d.y; c02 -= fc.x * d.z;
      c10 -= fc.y * d.x; c11 -= fc.y * d.y; c12 -= fc.y * d.z;
      c20 -= fc.z * d.x; c21 -= fc.z * d.y; c22 -= fc.z * d.z;
      ++menisci;
    }
    return true;
  };
  for (std::size_t i = ilo; i < ihi; ++i) {
    // Particle i stays in registers; only the partner j is gathered and scattered.
    const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
    const V3 vi{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], wz[i]};
    [[maybe_unused]] const double imi = im[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
      const std::uint32_t pk = packed[q];
      const std::uint32_t j = pk & PairList::kIndexMask;
      const V3 sh = shift[pk >> PairList::kIndexBits];
      const V3 d{x[j] - xi + sh.x, y[j] - yi + sh.y, z[j] - zi + sh.z};
      const double r2 = norm2(d);
      const double rj = rad[j], rs = ri + rj;
      if (r2 >= rs * rs) {
        // The springs break on separation. Usually already empty: test that first so the
        // unpredictable contact test above is the only hard branch.
        if (!state[q].empty()) state[q] = PairState{};
        if constexpr (kRolling) {
          if (!rolling[q].empty()) rolling[q] = RollingState{};
        }
        if constexpr (kWet) {
          // The meniscus may survive (contacts_then_stretched) or form at a distance (all_admissible).
          capillary::Meniscus& mq = menisc[q];
          if (!mq.present && !lookup_apart) continue;  // capillary_pair would return none
          V3 fc;
          if (capillary(i, j, ri, rj, std::sqrt(r2), rs, d, false, mq, bcache[q], fc)) {
            fxi += fc.x; fyi += fc.y; fzi += fc.z;
            if (j < own_hi) {
              fx[j] -= fc.x; fy[j] -= fc.y; fz[j] -= fc.z;
            } else {
              store_slot(in.slots, in.slot_of[q], -fc.x, -fc.y, -fc.z, 0.0, 0.0, 0.0);
            }
          }
        }
        continue;
      }
      const double dist = std::sqrt(r2);
      const V3T<double> affine{l00 * d.x + l01 * d.y + l02 * d.z, l10 * d.x + l11 * d.y + l12 * d.z,
                               l20 * d.x + l21 * d.y + l22 * d.z};
      const Contact<double> g =
          make_contact<double>(v3t(d), dist, ri, rj, V3T<double>{vx[j] - vi.x, vy[j] - vi.y, vz[j] - vi.z}, affine,
                               v3t(wi), V3T<double>{wx[j], wy[j], wz[j]});
      PairConsts<double> c{0.0, 0.0, 0.0};  // as the lanes load them (law.h)
      if constexpr (Law::kNeedsMass) c.meff = in.reduced_mass != nullptr ? in.reduced_mass[q] : 1.0 / (imi + im[j]);
      if constexpr (Law::kNeedsReducedRadius) c.reduced_radius = in.reduced_radius[q];
      if constexpr (Law::kCachesRollingDamping) c.rolling_damping = in.rolling_damping[q];
      V3T<double> fs = v3t(state[q].shear_force_n);
      V3T<double> fr = kRolling ? v3t(rolling[q].spring_n) : V3T<double>{0.0, 0.0, 0.0};
      const PairOut<double> pf = Law::apply(prm, g, c, dt, fs, fr);
      state[q].shear_force_n = v3(fs);
      if constexpr (kRolling) rolling[q].spring_n = v3(fr);
      const V3 f = v3(pf.force_on_1), nft = v3(pf.n_cross_ft);
      V3 ftot = f;  // contact plus (wet) capillary force on i
      if constexpr (kWet) {
        V3 fc;
        if (capillary(i, j, ri, rj, dist, rs, d, true, menisc[q], bcache[q], fc)) ftot = f + fc;
      }
      fxi += ftot.x; fyi += ftot.y; fzi += ftot.z;
      // With rolling, the torques on i and j themselves, r_i n x ft + M and r_j n x ft - M (the
      // lanes form the same, pair_lanes.inc); without, n x ft, scaled by r_i once per row.
      [[maybe_unused]] V3 tj{0.0, 0.0, 0.0};
      if constexpr (kRolling) {
        const V3 m = v3(pf.rolling_on_1);
        txi += ri * nft.x + m.x; tyi += ri * nft.y + m.y; tzi += ri * nft.z + m.z;
        tj = V3{rj * nft.x - m.x, rj * nft.y - m.y, rj * nft.z - m.z};
      } else {
        txi += nft.x; tyi += nft.y; tzi += nft.z;
      }
      if (j < own_hi) {  // rows and partners are spatially sorted: nearly always true
        fx[j] -= ftot.x; fy[j] -= ftot.y; fz[j] -= ftot.z;
        if constexpr (kRolling) {
          tx[j] += tj.x; ty[j] += tj.y; tz[j] += tj.z;
        } else {
          tx[j] += rj * nft.x; ty[j] += rj * nft.y; tz[j] += rj * nft.z;
        }
      } else if constexpr (kRolling) {
        store_slot(in.slots, in.slot_of[q], -ftot.x, -ftot.y, -ftot.z, tj.x, tj.y, tj.z);
      } else {
        store_slot(in.slots, in.slot_of[q], -ftot.x, -ftot.y, -ftot.z, rj * nft.x, rj * nft.y, rj * nft.z);
      }
      if constexpr (kMeasure) {
        // Love-Weber: force on 2 (= -f) times branch 1->2.
        s00 -= f.x * d.x; s01 -= f.x * d.y; s02 -= f.x * d.z;
        s10 -= f.y * d.x; s11 -= f.y * d.y; s12 -= f.y * d.z;
        s20 -= f.z * d.x; s21 -= f.z * d.y; s22 -= f.z * d.z;
        const double kn = Law::servo_stiffness(prm, ri, rj, g.overlap);
        const double inv_r2 = 1.0 / r2;
        k0 += kn * d.x * d.x * d.x * d.x * inv_r2;
        k1 += kn * d.y * d.y * d.y * d.y * inv_r2;
        k2 += kn * d.z * d.z * d.z * d.z * inv_r2;
        fsum += std::sqrt(norm2(f));
        energy += Law::elastic_energy(prm, ri, rj, g.overlap, fs, fr);
        ++contacts;
      }
    }
    fx[i] += fxi; fy[i] += fyi; fz[i] += fzi;
    if constexpr (kRolling) {
      tx[i] += txi; ty[i] += tyi; tz[i] += tzi;
    } else {
      tx[i] += ri * txi; ty[i] += ri * tyi; tz[i] += ri * tzi;
    }
  }
  if constexpr (kMeasure) *chain = a;
}

// Wet, unmeasured: the capillary law for the pairs pass 1 left (b.slow: a contact whose bridge is
// not cached yet, a meniscus apart, or any pair apart in all_admissible), its force added to the
// buffered one (as the scalar kernel's f + fc; a pair apart: 0 + fc), in row order (so the first
// out-of-table pair is the scalar kernel's). The common case, a contact with its cached bridge,
// was done in pass 1; a pair apart without a meniscus has no force.
// kMeasure: each slow pair's capillary terms also go to b.terms (measure_block adds them).
template <bool kMeasure>
[[gnu::always_inline]] inline void capillary_pass(const ForceInputs& in, std::uint32_t q0, PairBuffer& b,
                                                  RowSums& sums) {
  const capillary::CapillaryParams& cap = *in.capillary;
  const bool bridges_apart = cap.mode != capillary::MeniscusMode::contacts_only;
  const double *x = in.x, *y = in.y, *z = in.z, *rad = in.radius;
  for (std::uint32_t n = 0; n < b.nslow; ++n) {
    const std::uint32_t q = b.slow[n];
    const std::uint32_t pk = in.packed[q];
    const std::uint32_t j = pk & PairList::kIndexMask, i = in.owner[q];
    const V3 sh = in.shift[pk >> PairList::kIndexBits];
    const V3 d{x[j] - x[i] + sh.x, y[j] - y[i] + sh.y, z[j] - z[i] + sh.z};
    const double r2 = norm2(d);
    const double ri = rad[i], rj = rad[j], rs = ri + rj;
    const bool in_contact = !(r2 >= rs * rs);
    V3 fc;
    const bool has = capillary_force(cap, bridges_apart, i, j, ri, rj, std::sqrt(r2), rs, d, in_contact,
                                     in.meniscus[q], in.bridge[q], sums, fc);
    if (has) {
      const std::uint32_t k = q - q0;
      b.fx[k] = b.fx[k] + fc.x;
      b.fy[k] = b.fy[k] + fc.y;
      b.fz[k] = b.fz[k] + fc.z;
    }
    if constexpr (kMeasure) {
      if (has) {  // else pass 1's zeros stand (a pair it left had no cached bridge)
        const std::uint32_t k = q - q0;
        MeasureTerms& m = *b.terms;
        const double t[9] = {fc.x * d.x, fc.x * d.y, fc.x * d.z, fc.y * d.x, fc.y * d.y,
                             fc.y * d.z, fc.z * d.x, fc.z * d.y, fc.z * d.z};
        for (int c = 0; c < 9; ++c) m.capillary[c][k] = t[c];
        m.meniscus[k] = 1.0;
      }
    }
  }
}

// A measuring step's sums over a block's pairs [q0, q0 + n), after pass 1 and the capillary pass:
// the chunk's chains continued in pair order with the terms they left (MeasureTerms: the scalar
// rows' expressions, zero for a pair without one), so that a measured blocked step gives the scalar
// rows' sums bit for bit. A zero term leaves a sum unchanged: x - 0 and x + 0 are x for every x a
// sum here can hold (the sums start at +0, and none reaches -0: a difference of equal values is +0).
// kShear = false: the moments' diagonal chains only (c = 0, 4, 8), each continued exactly as with
// kShear, so their sums are the same bits; the off-diagonal chains are left as they were (the
// step reports them as not measured, ForceInputs::measure_shear).
template <bool kWet, bool kShear>
[[gnu::always_inline]] inline void measure_terms(const MeasureTerms& m, std::uint32_t n, MeasureChain& chain) {
  constexpr int kStride = kShear ? 1 : 4;
  MeasureChain a = chain;
  for (std::uint32_t k = 0; k < n; ++k) {
    for (int c = 0; c < 9; c += kStride) a.s[c] -= m.moment[c][k];
    for (int c = 0; c < 3; ++c) a.k[c] += m.stiffness[c][k];
    a.fsum += m.force[k];
    a.energy += m.energy[k];
    a.contacts += static_cast<std::int64_t>(m.contact[k]);
    if constexpr (kWet) {
      for (int c = 0; c < 9; c += kStride) a.c[c] -= m.capillary[c][k];
      a.menisci += static_cast<std::int64_t>(m.meniscus[k]);
    }
  }
  chain = a;
}
template <bool kWet>
[[gnu::noinline]] void measure_block(const MeasureTerms& m, std::uint32_t n, MeasureChain& chain, bool shear) {
  if (shear)
    measure_terms<kWet, true>(m, n, chain);
  else
    measure_terms<kWet, false>(m, n, chain);
}

// The rare partner in a later chunk (pass 2): pair q's share of buffered pair k, to its halo slot.
// Out of line, so that the hot loop keeps no copies of the pair's values for it.
template <bool kRolling>
[[gnu::noinline, gnu::cold]] void push_slot(const PairBuffer& b, std::uint32_t k, std::uint32_t q,
                                             const ForceInputs& in) {
  if constexpr (kRolling) {  // b.m*: the torque on j (pair_lanes.inc)
    store_slot(in.slots, in.slot_of[q], -b.fx[k], -b.fy[k], -b.fz[k], b.mx[k], b.my[k], b.mz[k]);
  } else {
    const double rj = in.radius[in.packed[q] & PairList::kIndexMask];
    store_slot(in.slots, in.slot_of[q], -b.fx[k], -b.fy[k], -b.fz[k], rj * b.tx[k], rj * b.ty[k], rj * b.tz[k]);
  }
}

// Pass 2 of a block: rows [i, iend), their buffered forces summed on i and scattered to j, as the
// scalar rows do, in the same order. Out of line on purpose: inlined into the kernel, this loop
// kept its sums and output pointers on the stack (measured: a third of the dry step).
template <bool kRolling>
[[gnu::noinline]] void scatter_block(const PairBuffer& b, const ForceInputs& in, const ForceOutputs& out, std::size_t i,
                                     std::size_t iend, std::uint32_t q0, std::size_t own_hi) {
  const std::uint32_t* first = in.first;
  const std::uint32_t* packed = in.packed;
  const double* rad = in.radius;
  double* __restrict fx = out.fx;
  double* __restrict fy = out.fy;
  double* __restrict fz = out.fz;
  double* __restrict tx = out.tx;
  double* __restrict ty = out.ty;
  double* __restrict tz = out.tz;
  for (; i < iend; ++i) {
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
      const std::uint32_t k = q - q0;
      const std::uint32_t j = packed[q] & PairList::kIndexMask;
      const double gx = b.fx[k], gy = b.fy[k], gz = b.fz[k], ux = b.tx[k], uy = b.ty[k], uz = b.tz[k];
      fxi += gx; fyi += gy; fzi += gz;
      txi += ux; tyi += uy; tzi += uz;
      if (j < own_hi) [[likely]] {
        fx[j] -= gx; fy[j] -= gy; fz[j] -= gz;
        if constexpr (kRolling) {  // b.t*, b.m*: the torques on i and on j themselves (pair_lanes.inc)
          tx[j] += b.mx[k]; ty[j] += b.my[k]; tz[j] += b.mz[k];
        } else {
          const double rj = rad[j];
          tx[j] += rj * ux; ty[j] += rj * uy; tz[j] += rj * uz;
        }
      } else {
        push_slot<kRolling>(b, k, q, in);
      }
    }
    fx[i] += fxi; fy[i] += fyi; fz[i] += fzi;
    if constexpr (kRolling) {
      tx[i] += txi; ty[i] += tyi; tz[i] += tzi;
    } else {
      const double ri = rad[i];
      tx[i] += ri * txi; ty[i] += ri * tyi; tz[i] += ri * tzi;
    }
  }
}

// Integrates particles [lo, hi) minus the deferred runs (FusedIntegration), advancing the
// cursor d over the runs (sorted; the blocks come in ascending order).
void integrate_fused(FusedIntegration& fi, std::size_t& d, std::size_t lo, std::size_t hi) {
  double force_sum = 0.0;
  while (lo < hi) {
    while (d < fi.ndeferred && fi.deferred[d].second <= lo) ++d;
    std::size_t end = hi;
    if (d < fi.ndeferred && fi.deferred[d].first < hi) {
      if (fi.deferred[d].first <= lo) {  // lo is deferred: skip to the end of the run
        lo = std::min<std::size_t>(hi, fi.deferred[d].second);
        continue;
      }
      end = fi.deferred[d].first;
    }
    double u2 = 0.0;
    Particles& P = *fi.particles;
    add_halo(*fi.halo, P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data(), lo, end);
    fi.integrate(P, *fi.pairs, *fi.consts, lo, end, false, fi.kin, u2, force_sum);
    fi.max_u2 = std::max(fi.max_u2, u2);
    lo = end;
  }
}

// kMeasure: the measuring sums too (measure_block after each block, the long rows' scalar rows
// continuing the same chain).
template <class Law, bool kWet, bool kMeasure>
[[gnu::always_inline]] inline void rows_blocked(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                                 std::size_t ihi, std::size_t own_hi, RowSums& sums,
                                                 FusedIntegration* fused, MeasureChain* chain) {
  constexpr bool kRolling = Law::RollingModel::kActive;
  const std::uint32_t* first = in.first;
  const PairPassFn pass = (kMeasure ? (kWet ? in.kernels->wet_measure : in.kernels->dry_measure)
                                     : (kWet ? in.kernels->wet : in.kernels->dry))[in.law];
  PairBuffer b;
  [[maybe_unused]] std::conditional_t<kMeasure, MeasureTerms, char> terms;  // 50 KiB: measuring steps only
  if constexpr (kMeasure) b.terms = &terms;
  std::size_t d = 0;  // cursor in fused->deferred
  std::size_t i = ilo;
  while (i < ihi) {
    const std::uint32_t q0 = first[i];
    std::size_t iend = i;
    while (iend < ihi && first[iend + 1] - q0 <= kBlock) ++iend;
    if (iend == i) {  // one row longer than a block: the scalar rows
      rows<Law, kMeasure, kWet>(in, out, i, i + 1, own_hi, sums, chain);
      iend = i + 1;
    } else {
      b.nslow = 0;
      pass(in, q0, first[iend], b);
      if constexpr (kWet) capillary_pass<kMeasure>(in, q0, b, sums);
      if constexpr (kMeasure) measure_block<kWet>(terms, first[iend] - q0, *chain, in.measure_shear);
      scatter_block<kRolling>(b, in, out, i, iend, q0, own_hi);
    }
    if (fused != nullptr) integrate_fused(*fused, d, i, iend);
    i = iend;
  }
  if (fused != nullptr) fused->done = true;
}

// One chunk's rows with the law the inputs name: the blocked kernel or the scalar rows, measuring
// or not (the measuring sums go to sums once, at the end).
template <bool kWet>
void run_rows(bool blocked, bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
              std::size_t ihi, std::size_t own_hi, RowSums& sums, FusedIntegration* fused) {
  const ContactLaw c = static_cast<ContactLaw>(in.law / kRollingModelCount);
  const RollingModel r = static_cast<RollingModel>(in.law % kRollingModelCount);
  MeasureChain chain;
  with_law(c, r, [&]<class Law, int>() {
    if (blocked) {
      measure ? rows_blocked<Law, kWet, true>(in, out, ilo, ihi, own_hi, sums, fused, &chain)
              : rows_blocked<Law, kWet, false>(in, out, ilo, ihi, own_hi, sums, fused, nullptr);
    } else {
      measure ? rows<Law, true, kWet>(in, out, ilo, ihi, own_hi, sums, &chain)
              : rows<Law, false, kWet>(in, out, ilo, ihi, own_hi, sums);
    }
  });
  if (measure) add_chain(sums, chain, kWet);
}

}  // namespace

// The blocked kernel, measuring or not, unless the scene asks for the scalar rows
// (PairKernel::scalar) or a dry chunk is small (automatic: fewer pairs than the table's
// blocked_min_pairs); every choice gives the same bits, measured sums included.
void accumulate_rows(bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo, std::size_t ihi,
                     std::size_t own_hi, RowSums& sums, FusedIntegration* fused) {
  if (fused != nullptr) fused->done = false;
#if PENDULAR_DEM_WET
  if (in.capillary != nullptr) {
    run_rows<true>(in.pair_kernel != PairKernel::scalar, measure, in, out, ilo, ihi, own_hi, sums, nullptr);
    return;
  }
#endif
  // A small dry chunk (a few thousand pairs) stays in the inner caches and its contact pattern is
  // learnt by the branch predictor: there the scalar rows are faster (measured, see docs/dem.md);
  // both give the same bits.
  const bool blocked = in.pair_kernel == PairKernel::blocked ||
                       (in.pair_kernel == PairKernel::automatic &&
                        in.first[ihi] - in.first[ilo] >= in.kernels->blocked_min_pairs);
  run_rows<false>(blocked, measure, in, out, ilo, ihi, own_hi, sums, fused);
}

}  // namespace pendular::dem::detail
