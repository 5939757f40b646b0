#include "dem/force_kernel.h"

#include <cmath>
#include <vector>

#include "dem/contact_law.h"
#include "dem/pair_list.h"

namespace pendular::dem::detail {

namespace {

template <class Law, bool kMeasure>
[[gnu::always_inline]] inline void rows(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                         std::size_t ihi, RowSums& sums) {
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
        // Dry law: the spring breaks on separation. Usually already empty: test that first so
        // the unpredictable contact test above is the only hard branch.
        if (!state[q].empty()) state[q] = PairState{};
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
      fxi += f.x; fyi += f.y; fzi += f.z;
      fx[j] -= f.x; fy[j] -= f.y; fz[j] -= f.z;
      txi += pf.n_cross_ft.x; tyi += pf.n_cross_ft.y; tzi += pf.n_cross_ft.z;
      tx[j] += rj * pf.n_cross_ft.x; ty[j] += rj * pf.n_cross_ft.y; tz[j] += rj * pf.n_cross_ft.z;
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
  } else {
    (void)sums;
  }
}


// Three passes over the rows instead of one: (1) a distance test that compacts the touching pairs
// (branch-free; about half the list pairs are only within the skin), (2) the law over the
// compacted contacts as one SIMD loop (gathers; no scatter, results go to per-contact arrays),
// (3) state write-back and force/torque scatter.
struct Scratch {
  std::vector<std::uint32_t> q, i;
  std::vector<double> f[6], st[3];
  void reserve(std::size_t n) {
    if (q.size() >= n) return;
    q.resize(n);
    i.resize(n);
    for (auto& v : f) v.resize(n);
    for (auto& v : st) v.resize(n);
  }
};

template <class Law, bool kMeasure>
[[gnu::always_inline]] inline void rows_simd(const ForceInputs& in, const ForceOutputs& out, std::size_t ilo,
                                              std::size_t ihi, RowSums& sums) {
  static thread_local Scratch sc;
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
  sc.reserve(first[ihi] - first[ilo] + 1);
  std::uint32_t* cq = sc.q.data();
  std::uint32_t* ci = sc.i.data();
  // Pass 1.
  std::size_t nc = 0;
  for (std::size_t i = ilo; i < ihi; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
    for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
      const std::uint32_t pk = packed[q];
      const std::uint32_t j = pk & PairList::kIndexMask;
      const V3 sh = shift[pk >> PairList::kIndexBits];
      const double dx = x[j] - xi + sh.x, dy = y[j] - yi + sh.y, dz = z[j] - zi + sh.z;
      const double rs = ri + rad[j];
      const bool touching = dx * dx + dy * dy + dz * dz < rs * rs;
      cq[nc] = q;
      ci[nc] = static_cast<std::uint32_t>(i);
      nc += touching ? 1u : 0u;
      // Dry law: the spring breaks on separation (rare, so a predictable branch).
      if (!touching & !state[q].empty()) state[q] = PairState{};
    }
  }
  // Pass 2.
  double* __restrict ofx = sc.f[0].data();
  double* __restrict ofy = sc.f[1].data();
  double* __restrict ofz = sc.f[2].data();
  double* __restrict ogx = sc.f[3].data();
  double* __restrict ogy = sc.f[4].data();
  double* __restrict ogz = sc.f[5].data();
  double* __restrict osx = sc.st[0].data();
  double* __restrict osy = sc.st[1].data();
  double* __restrict osz = sc.st[2].data();
  double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
  double k0 = 0, k1 = 0, k2 = 0, fsum = 0, energy = 0;
#pragma omp simd reduction(+ : s00, s01, s02, s10, s11, s12, s20, s21, s22, k0, k1, k2, fsum, energy)
  for (std::size_t c = 0; c < nc; ++c) {
    const std::uint32_t q = cq[c], i = ci[c];
    const std::uint32_t pk = packed[q];
    const std::uint32_t j = pk & PairList::kIndexMask;
    const std::uint32_t code = pk >> PairList::kIndexBits;
    const V3 d{x[j] - x[i] + shift[code].x, y[j] - y[i] + shift[code].y, z[j] - z[i] + shift[code].z};
    const double r2 = norm2(d);
    const double ri = rad[i], rj = rad[j];
    const double dist = std::sqrt(r2);
    const V3 affine{l00 * d.x + l01 * d.y + l02 * d.z, l10 * d.x + l11 * d.y + l12 * d.z,
                    l20 * d.x + l21 * d.y + l22 * d.z};
    const ContactGeometry g = make_geometry(d, dist, ri, rj, V3{vx[j] - vx[i], vy[j] - vy[i], vz[j] - vz[i]},
                                            affine, V3{wx[i], wy[i], wz[i]}, V3{wx[j], wy[j], wz[j]});
    const double meff = Law::DampingModel::kActive ? 1.0 / (im[i] + im[j]) : 0.0;
    PairState st = state[q];
    const PairForce pf = Law::apply(prm, g, meff, dt, st);
    ofx[c] = pf.force_on_1.x;
    ofy[c] = pf.force_on_1.y;
    ofz[c] = pf.force_on_1.z;
    ogx[c] = pf.n_cross_ft.x;
    ogy[c] = pf.n_cross_ft.y;
    ogz[c] = pf.n_cross_ft.z;
    osx[c] = st.shear_force_n.x;
    osy[c] = st.shear_force_n.y;
    osz[c] = st.shear_force_n.z;
    if constexpr (kMeasure) {
      const V3 f = pf.force_on_1;
      s00 -= f.x * d.x; s01 -= f.x * d.y; s02 -= f.x * d.z;
      s10 -= f.y * d.x; s11 -= f.y * d.y; s12 -= f.y * d.z;
      s20 -= f.z * d.x; s21 -= f.z * d.y; s22 -= f.z * d.z;
      const ContactPhysics ph = Law::physics(prm, ri, rj);
      const double inv_r2 = 1.0 / r2;
      k0 += ph.kn_n_per_m * d.x * d.x * d.x * d.x * inv_r2;
      k1 += ph.kn_n_per_m * d.y * d.y * d.y * d.y * inv_r2;
      k2 += ph.kn_n_per_m * d.z * d.z * d.z * d.z * inv_r2;
      fsum += std::sqrt(norm2(f));
      energy += 0.5 * ph.kn_n_per_m * g.overlap_m * g.overlap_m + 0.5 * norm2(st.shear_force_n) / ph.ks_n_per_m;
    }
  }
  // Pass 3.
  double *fx = out.fx, *fy = out.fy, *fz = out.fz, *tx = out.tx, *ty = out.ty, *tz = out.tz;
  for (std::size_t c = 0; c < nc; ++c) {
    const std::uint32_t q = cq[c], i = ci[c];
    state[q].shear_force_n = {osx[c], osy[c], osz[c]};
    const std::uint32_t j = packed[q] & PairList::kIndexMask;
    const double ri = rad[i], rj = rad[j];
    fx[i] += ofx[c]; fy[i] += ofy[c]; fz[i] += ofz[c];
    fx[j] -= ofx[c]; fy[j] -= ofy[c]; fz[j] -= ofz[c];
    tx[i] += ri * ogx[c]; ty[i] += ri * ogy[c]; tz[i] += ri * ogz[c];
    tx[j] += rj * ogx[c]; ty[j] += rj * ogy[c]; tz[j] += rj * ogz[c];
  }
  if constexpr (kMeasure) {
    const double m[9] = {s00, s01, s02, s10, s11, s12, s20, s21, s22};
    for (int k = 0; k < 9; ++k) sums.moment[k] += m[k];
    sums.stiffness[0] += k0;
    sums.stiffness[1] += k1;
    sums.stiffness[2] += k2;
    sums.force_sum += fsum;
    sums.energy += energy;
    sums.contacts += static_cast<std::int64_t>(nc);
  } else {
    (void)sums;
  }
}
}  // namespace

// One clone per instruction set, chosen at load time by the dynamic linker (ifunc).
[[gnu::target_clones("arch=haswell", "default")]] void accumulate_rows(KernelLaw law, bool measure,
                                                                        const ForceInputs& in,
                                                                        const ForceOutputs& out, std::size_t ilo,
                                                                        std::size_t ihi, RowSums& sums) {
  if (law == KernelLaw::kPaper) {
    measure ? rows_simd<PaperLaw, true>(in, out, ilo, ihi, sums) : rows_simd<PaperLaw, false>(in, out, ilo, ihi, sums);
  } else {
    measure ? rows_simd<PeerLaw, true>(in, out, ilo, ihi, sums) : rows_simd<PeerLaw, false>(in, out, ilo, ihi, sums);
  }
}

}  // namespace pendular::dem::detail
