#include "dem/force_kernel.h"

#include <cmath>

#include "dem/contact_law.h"
#include "dem/pair_list.h"
// The inline law (header only); its wet instantiations below exist only with PENDULAR_DEM_WET,
// so a dry-only build never references the table lookup.
#include "wet/capillary_pair.h"

namespace pendular::dem::detail {

namespace {

// kWet: the capillary law on top of Law (in.capillary non-null, mode != dry). kWet = false is the
// dry kernel, unchanged: every wet statement is behind `if constexpr (kWet)`.
template <class Law, bool kMeasure, bool kWet>
[[gnu::always_inline]] inline void rows(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                         std::size_t ihi, std::size_t own_hi,
                                         std::vector<ForeignContribution>& foreign, RowSums& sums) {
  const double *x = in.x, *y = in.y, *z = in.z, *vx = in.vx, *vy = in.vy, *vz = in.vz;
  const double *wx = in.wx, *wy = in.wy, *wz = in.wz, *rad = in.radius, *im = in.inv_mass;
  const std::uint32_t* first = in.first;
  const std::uint32_t* packed = in.packed;
  PairState* state = in.state;
  const V3* shift = in.shift;
  const double l00 = in.l[0], l01 = in.l[1], l02 = in.l[2], l10 = in.l[3], l11 = in.l[4], l12 = in.l[5],
               l20 = in.l[6], l21 = in.l[7], l22 = in.l[8];
  const LawParams prm = in.params;
  const double dt = in.dt_s;
  double *fx = out.fx, *fy = out.fy, *fz = out.fz, *tx = out.tx, *ty = out.ty, *tz = out.tz;
  double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
  double k0 = 0, k1 = 0, k2 = 0, fsum = 0, energy = 0;
  std::int64_t contacts = 0;
  [[maybe_unused]] const wet::CapillaryParams* cap = in.capillary;
  [[maybe_unused]] wet::Meniscus* menisc = in.meniscus;
  [[maybe_unused]] double c00 = 0, c01 = 0, c02 = 0, c10 = 0, c11 = 0, c12 = 0, c20 = 0, c21 = 0, c22 = 0;
  [[maybe_unused]] std::int64_t menisci = 0;
  // all_admissible looks every listed pair up; the history modes only pairs holding a meniscus.
  [[maybe_unused]] const bool lookup_apart = kWet && cap->mode == wet::MeniscusMode::all_admissible;
  // One pair's capillary force on i (towards j), with its Love–Weber moment and the first
  // out-of-table pair recorded; false when the pair holds no bridge. Used apart and in contact.
  [[maybe_unused]] const auto capillary = [&](std::size_t i, std::uint32_t j, double ri, double rj, double dist,
                                              double rs, const V3& d, bool in_contact, wet::Meniscus& m,
                                              V3& fc) [[gnu::always_inline]] {
    const wet::CapillaryResult cr = wet::capillary_pair(*cap, ri, rj, dist - rs, in_contact, m);
    if (cr.status == wet::CapillaryStatus::bridge) {
      fc = (cr.force_n / dist) * d;
      if constexpr (kMeasure) {
        c00 -= fc.x * d.x; c01 -= fc.x * d.y; c02 -= fc.x * d.z;
        c10 -= fc.y * d.x; c11 -= fc.y * d.y; c12 -= fc.y * d.z;
        c20 -= fc.z * d.x; c21 -= fc.z * d.y; c22 -= fc.z * d.z;
        ++menisci;
      }
      return true;
    }
    if (cr.status == wet::CapillaryStatus::out_of_domain && !sums.domain_error) {
      sums.domain_error = true;
      sums.error_i = static_cast<std::uint32_t>(i);
      sums.error_j = j;
    }
    return false;
  };
  for (std::size_t i = ilo; i < ihi; ++i) {
    // Particle i stays in registers; only the partner j is gathered and scattered.
    const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
    const V3 vi{vx[i], vy[i], vz[i]}, wi{wx[i], wy[i], wz[i]};
    const double imi = im[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
      const std::uint32_t pk = packed[q];
      const std::uint32_t j = pk & PairList::kIndexMask;
      const V3 sh = shift[pk >> PairList::kIndexBits];
      const V3 d{x[j] - xi + sh.x, y[j] - yi + sh.y, z[j] - zi + sh.z};
      const double r2 = norm2(d);
      const double rj = rad[j], rs = ri + rj;
      if (r2 >= rs * rs) {
        if constexpr (kWet) {
          // The spring breaks on separation; the meniscus may survive (contacts_then_stretched)
          // or form at a distance (all_admissible).
          if (!state[q].empty()) state[q] = PairState{};
          wet::Meniscus& mq = menisc[q];
          if (!mq.present && !lookup_apart) continue;  // capillary_pair would return none
          V3 fc;
          if (capillary(i, j, ri, rj, std::sqrt(r2), rs, d, false, mq, fc)) {
            fxi += fc.x; fyi += fc.y; fzi += fc.z;
            if (j < own_hi) {
              fx[j] -= fc.x; fy[j] -= fc.y; fz[j] -= fc.z;
            } else {
              foreign.push_back({j, {-fc.x, -fc.y, -fc.z, 0.0, 0.0, 0.0}});
            }
          }
        } else {
          // Dry law: the spring breaks on separation. Usually already empty: test that first so
          // the unpredictable contact test above is the only hard branch.
          if (!state[q].empty()) state[q] = PairState{};
        }
        continue;
      }
      const double dist = std::sqrt(r2);
      const V3 affine{l00 * d.x + l01 * d.y + l02 * d.z, l10 * d.x + l11 * d.y + l12 * d.z,
                      l20 * d.x + l21 * d.y + l22 * d.z};
      const ContactGeometry g = make_geometry(d, dist, ri, rj, V3{vx[j] - vi.x, vy[j] - vi.y, vz[j] - vi.z},
                                              affine, wi, V3{wx[j], wy[j], wz[j]});
      const double meff = Law::DampingModel::kActive ? 1.0 / (imi + im[j]) : 0.0;
      const PairForce pf = Law::apply(prm, g, meff, dt, state[q]);
      const V3 f = pf.force_on_1;
      V3 ftot = f;  // contact plus (wet) capillary force on i
      if constexpr (kWet) {
        V3 fc;
        if (capillary(i, j, ri, rj, dist, rs, d, true, menisc[q], fc)) ftot = f + fc;
      }
      fxi += ftot.x; fyi += ftot.y; fzi += ftot.z;
      txi += pf.n_cross_ft.x; tyi += pf.n_cross_ft.y; tzi += pf.n_cross_ft.z;
      if (j < own_hi) {  // rows and partners are spatially sorted: nearly always true
        fx[j] -= ftot.x; fy[j] -= ftot.y; fz[j] -= ftot.z;
        tx[j] += rj * pf.n_cross_ft.x; ty[j] += rj * pf.n_cross_ft.y; tz[j] += rj * pf.n_cross_ft.z;
      } else {
        foreign.push_back(
            {j, {-ftot.x, -ftot.y, -ftot.z, rj * pf.n_cross_ft.x, rj * pf.n_cross_ft.y, rj * pf.n_cross_ft.z}});
      }
      if constexpr (kMeasure) {
        // Love-Weber: force on 2 (= -f) times branch 1->2.
        s00 -= f.x * d.x; s01 -= f.x * d.y; s02 -= f.x * d.z;
        s10 -= f.y * d.x; s11 -= f.y * d.y; s12 -= f.y * d.z;
        s20 -= f.z * d.x; s21 -= f.z * d.y; s22 -= f.z * d.z;
        const ContactPhysics ph = Law::physics(prm, ri, rj);
        const double inv_r2 = 1.0 / r2;
        k0 += ph.kn_n_per_m * d.x * d.x * d.x * d.x * inv_r2;
        k1 += ph.kn_n_per_m * d.y * d.y * d.y * d.y * inv_r2;
        k2 += ph.kn_n_per_m * d.z * d.z * d.z * d.z * inv_r2;
        fsum += std::sqrt(norm2(f));
        energy += 0.5 * ph.kn_n_per_m * g.overlap_m * g.overlap_m +
                  0.5 * norm2(state[q].shear_force_n) / ph.ks_n_per_m;
        ++contacts;
      }
    }
    fx[i] += fxi; fy[i] += fyi; fz[i] += fzi;
    tx[i] += ri * txi; ty[i] += ri * tyi; tz[i] += ri * tzi;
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

}  // namespace

// One clone per instruction set, chosen at load time by the dynamic linker (ifunc).
void accumulate_rows(KernelLaw law, bool measure, const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                     std::size_t ihi, std::size_t own_hi, std::vector<ForeignContribution>& foreign,
                     RowSums& sums) {
#if PENDULAR_DEM_WET
  if (in.capillary != nullptr) {
    if (law == KernelLaw::kPaper) {
      measure ? rows<PaperLaw, true, true>(in, out, ilo, ihi, own_hi, foreign, sums)
              : rows<PaperLaw, false, true>(in, out, ilo, ihi, own_hi, foreign, sums);
    } else {
      measure ? rows<PeerLaw, true, true>(in, out, ilo, ihi, own_hi, foreign, sums)
              : rows<PeerLaw, false, true>(in, out, ilo, ihi, own_hi, foreign, sums);
    }
    return;
  }
#endif
  if (law == KernelLaw::kPaper) {
    measure ? rows<PaperLaw, true, false>(in, out, ilo, ihi, own_hi, foreign, sums)
            : rows<PaperLaw, false, false>(in, out, ilo, ihi, own_hi, foreign, sums);
  } else {
    measure ? rows<PeerLaw, true, false>(in, out, ilo, ihi, own_hi, foreign, sums)
            : rows<PeerLaw, false, false>(in, out, ilo, ihi, own_hi, foreign, sums);
  }
}

}  // namespace pendular::dem::detail
