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

// The scalar rows: the geometry (law/geometry.h) and the law (law/law.h) with T = double, the same
// templates the SIMD lanes run; a branch on the contact test. kWet: the capillary law on top of Law
// (in.capillary non-null, mode != dry); kWet = false is the dry kernel: every wet statement is behind
// `if constexpr (kWet)`.
template <class Law, bool kMeasure, bool kWet>
[[gnu::always_inline]] inline void rows(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                         std::size_t ihi, std::size_t own_hi, RowSums& sums) {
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
  double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
  double k0 = 0, k1 = 0, k2 = 0, fsum = 0, energy = 0;
  std::int64_t contacts = 0;
  [[maybe_unused]] const capillary::CapillaryParams* cap = in.capillary;
  [[maybe_unused]] capillary::Meniscus* menisc = in.meniscus;
  [[maybe_unused]] BridgeCache* bcache = in.bridge;
  [[maybe_unused]] double c00 = 0, c01 = 0, c02 = 0, c10 = 0, c11 = 0, c12 = 0, c20 = 0, c21 = 0, c22 = 0;
  [[maybe_unused]] std::int64_t menisci = 0;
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
    [[maybe_unused]] double mxi = 0, myi = 0, mzi = 0;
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
      txi += nft.x; tyi += nft.y; tzi += nft.z;
      [[maybe_unused]] V3 mj{0.0, 0.0, 0.0};  // torque on j beyond r_j n x ft: the rolling moment
      if constexpr (kRolling) {
        mxi += pf.rolling_on_1.x; myi += pf.rolling_on_1.y; mzi += pf.rolling_on_1.z;
        mj = V3{-pf.rolling_on_1.x, -pf.rolling_on_1.y, -pf.rolling_on_1.z};
      }
      if (j < own_hi) {  // rows and partners are spatially sorted: nearly always true
        fx[j] -= ftot.x; fy[j] -= ftot.y; fz[j] -= ftot.z;
        if constexpr (kRolling) {
          tx[j] += rj * nft.x + mj.x; ty[j] += rj * nft.y + mj.y; tz[j] += rj * nft.z + mj.z;
        } else {
          tx[j] += rj * nft.x; ty[j] += rj * nft.y; tz[j] += rj * nft.z;
        }
      } else if constexpr (kRolling) {
        store_slot(in.slots, in.slot_of[q], -ftot.x, -ftot.y, -ftot.z, rj * nft.x + mj.x, rj * nft.y + mj.y,
                   rj * nft.z + mj.z);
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
      tx[i] += ri * txi + mxi; ty[i] += ri * tyi + myi; tz[i] += ri * tzi + mzi;
    } else {
      tx[i] += ri * txi; ty[i] += ri * tyi; tz[i] += ri * tzi;
    }
  }
  if constexpr (kMeasure) {
    const double m[9] = {s00, s01, s02, s10, s11, s12, s20, s21, s22};
    for (int c = 0; c < 9; ++c) sums.moment[c] += m[c];
    sums.stiffness[0] += k0;
    sums.stiffness[1] += k1;
    sums.stiffness[2] += k2;
    sums.force_sum += fsum;
    sums.energy += energy;
    sums.contacts += contacts;
    if constexpr (kWet) {
      const double c[9] = {c00, c01, c02, c10, c11, c12, c20, c21, c22};
      for (int k = 0; k < 9; ++k) sums.capillary_moment[k] += c[k];
      sums.menisci += menisci;
    }
  } else {
    (void)sums;
  }
}

// Wet, unmeasured: the capillary law for the pairs pass 1 left (b.slow: a contact whose bridge is
// not cached yet, a meniscus apart, or any pair apart in all_admissible), its force added to the
// buffered one (as the scalar kernel's f + fc; a pair apart: 0 + fc), in row order (so the first
// out-of-table pair is the scalar kernel's). The common case, a contact with its cached bridge,
// was done in pass 1; a pair apart without a meniscus has no force.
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
    if (capillary_force(cap, bridges_apart, i, j, ri, rj, std::sqrt(r2), rs, d, in_contact, in.meniscus[q],
                        in.bridge[q], sums, fc)) {
      const std::uint32_t k = q - q0;
      b.fx[k] = b.fx[k] + fc.x;
      b.fy[k] = b.fy[k] + fc.y;
      b.fz[k] = b.fz[k] + fc.z;
    }
  }
}

// The rare partner in a later chunk (pass 2): pair q's share of buffered pair k, to its halo slot.
// Out of line, so that the hot loop keeps no copies of the pair's values for it.
template <bool kRolling>
[[gnu::noinline, gnu::cold]] void push_slot(const PairBuffer& b, std::uint32_t k, std::uint32_t q, double rj,
                                             const ForceInputs& in) {
  if constexpr (kRolling) {
    store_slot(in.slots, in.slot_of[q], -b.fx[k], -b.fy[k], -b.fz[k], rj * b.tx[k] - b.mx[k], rj * b.ty[k] - b.my[k],
               rj * b.tz[k] - b.mz[k]);
  } else {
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
    [[maybe_unused]] double mxi = 0, myi = 0, mzi = 0;
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
      const std::uint32_t k = q - q0;
      const std::uint32_t j = packed[q] & PairList::kIndexMask;
      const double rj = rad[j];
      const double gx = b.fx[k], gy = b.fy[k], gz = b.fz[k], ux = b.tx[k], uy = b.ty[k], uz = b.tz[k];
      fxi += gx; fyi += gy; fzi += gz;
      txi += ux; tyi += uy; tzi += uz;
      if constexpr (kRolling) {
        mxi += b.mx[k]; myi += b.my[k]; mzi += b.mz[k];
      }
      if (j < own_hi) [[likely]] {
        fx[j] -= gx; fy[j] -= gy; fz[j] -= gz;
        if constexpr (kRolling) {
          tx[j] += rj * ux + -b.mx[k]; ty[j] += rj * uy + -b.my[k]; tz[j] += rj * uz + -b.mz[k];
        } else {
          tx[j] += rj * ux; ty[j] += rj * uy; tz[j] += rj * uz;
        }
      } else {
        push_slot<kRolling>(b, k, q, rj, in);
      }
    }
    const double ri = rad[i];
    fx[i] += fxi; fy[i] += fyi; fz[i] += fzi;
    if constexpr (kRolling) {
      tx[i] += ri * txi + mxi; ty[i] += ri * tyi + myi; tz[i] += ri * tzi + mzi;
    } else {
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

template <class Law, bool kWet>
[[gnu::always_inline]] inline void rows_blocked(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                                 std::size_t ihi, std::size_t own_hi, RowSums& sums,
                                                 FusedIntegration* fused) {
  constexpr bool kRolling = Law::RollingModel::kActive;
  const std::uint32_t* first = in.first;
  const PairPassFn pass = (kWet ? in.kernels->wet : in.kernels->dry)[in.law];
  PairBuffer b;
  std::size_t d = 0;  // cursor in fused->deferred
  std::size_t i = ilo;
  while (i < ihi) {
    const std::uint32_t q0 = first[i];
    std::size_t iend = i;
    while (iend < ihi && first[iend + 1] - q0 <= kBlock) ++iend;
    if (iend == i) {  // one row longer than a block: the scalar rows
      rows<Law, false, kWet>(in, out, i, i + 1, own_hi, sums);
      iend = i + 1;
    } else {
      b.nslow = 0;
      pass(in, q0, first[iend], b);
      if constexpr (kWet) capillary_pass(in, q0, b, sums);
      scatter_block<kRolling>(b, in, out, i, iend, q0, own_hi);
    }
    if (fused != nullptr) integrate_fused(*fused, d, i, iend);
    i = iend;
  }
  if (fused != nullptr) fused->done = true;
}

}  // namespace

// Dry unmeasured steps: the blocked kernel (small chunks: the scalar rows); measuring steps: the
// scalar rows; wet unmeasured steps: the blocked kernel.
void accumulate_rows(bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo, std::size_t ihi,
                     std::size_t own_hi, RowSums& sums, FusedIntegration* fused) {
  if (fused != nullptr) fused->done = false;
  const ContactLaw c = static_cast<ContactLaw>(in.law / kRollingModelCount);
  const RollingModel r = static_cast<RollingModel>(in.law % kRollingModelCount);
#if PENDULAR_DEM_WET
  if (in.capillary != nullptr) {
    with_law(c, r, [&]<class Law, int>() {
      measure ? rows<Law, true, true>(in, out, ilo, ihi, own_hi, sums)
              : rows_blocked<Law, true>(in, out, ilo, ihi, own_hi, sums, nullptr);
    });
    return;
  }
#endif
  // A small dry chunk (a few thousand pairs) stays in the inner caches and its contact pattern is
  // learnt by the branch predictor: there the scalar rows are faster (measured, see docs/dem.md);
  // both give the same bits.
  const bool blocked = !measure && (in.dry_kernel == DryKernel::blocked ||
                                    (in.dry_kernel == DryKernel::automatic &&
                                     in.first[ihi] - in.first[ilo] >= in.kernels->blocked_min_pairs));
  with_law(c, r, [&]<class Law, int>() {
    blocked ? rows_blocked<Law, false>(in, out, ilo, ihi, own_hi, sums, fused)
    : measure ? rows<Law, true, false>(in, out, ilo, ihi, own_hi, sums)
              : rows<Law, false, false>(in, out, ilo, ihi, own_hi, sums);
  });
}

}  // namespace pendular::dem::detail
