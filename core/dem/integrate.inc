// The leapfrog integration of a block of particles (Scene::step), included by scene.cpp (portable
// build) and force_kernel_avx2.cpp (AVX2, chosen per scene: Scene's simd()); internal
// linkage, as pair_lanes.inc. No FMA in either: both give the same bits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>

#include "dem/force_kernel.h"
#include "dem/pair_list.h"
#include "dem/particles.h"

namespace pendular::dem::detail {
namespace {

// Records [c0, c1) of the kinematics copy (ForceInputs::kin) from the arrays: four particles at a
// time, transposed in registers, so a record is three vector stores, not twelve scalar ones.
inline void write_kin(const Particles& P, double* kin, std::size_t c0, std::size_t c1) {
  using K4 = double __attribute__((vector_size(32)));
  using I4 = long __attribute__((vector_size(32)));
  // Rows l of (a, b, c, d)[i..i+4) (d null: zeros) to records p + l kKinStride. Pointers in,
  // nothing returned: no 32-byte vector crosses a call (the portable unit has no AVX ABI).
  const auto store4 = [](double* p, const double* a, const double* b, const double* c, const double* d) {
    K4 va, vb, vc, vd{0.0, 0.0, 0.0, 0.0};
    std::memcpy(&va, a, sizeof va);
    std::memcpy(&vb, b, sizeof vb);
    std::memcpy(&vc, c, sizeof vc);
    if (d != nullptr) std::memcpy(&vd, d, sizeof vd);
    const K4 t0 = __builtin_shuffle(va, vb, I4{0, 4, 2, 6}), t1 = __builtin_shuffle(va, vb, I4{1, 5, 3, 7});
    const K4 t2 = __builtin_shuffle(vc, vd, I4{0, 4, 2, 6}), t3 = __builtin_shuffle(vc, vd, I4{1, 5, 3, 7});
    const K4 r0 = __builtin_shuffle(t0, t2, I4{0, 1, 4, 5}), r1 = __builtin_shuffle(t1, t3, I4{0, 1, 4, 5});
    const K4 r2 = __builtin_shuffle(t0, t2, I4{2, 3, 6, 7}), r3 = __builtin_shuffle(t1, t3, I4{2, 3, 6, 7});
    std::memcpy(p, &r0, sizeof r0);
    std::memcpy(p + kKinStride, &r1, sizeof r1);
    std::memcpy(p + 2 * kKinStride, &r2, sizeof r2);
    std::memcpy(p + 3 * kKinStride, &r3, sizeof r3);
  };
  std::size_t i = c0;
  for (; i + 4 <= c1; i += 4) {
    double* r = kin + kKinStride * i;
    store4(r, &P.x[i], &P.y[i], &P.z[i], &P.radius[i]);
    store4(r + 4, &P.vx[i], &P.vy[i], &P.vz[i], &P.inv_mass[i]);
    store4(r + 8, &P.wx[i], &P.wy[i], &P.wz[i], nullptr);
  }
  for (; i < c1; ++i) {
    double* r = kin + kKinStride * i;
    r[0] = P.x[i]; r[1] = P.y[i]; r[2] = P.z[i]; r[3] = P.radius[i];
    r[4] = P.vx[i]; r[5] = P.vy[i]; r[6] = P.vz[i]; r[7] = P.inv_mass[i];
    r[8] = P.wx[i]; r[9] = P.wy[i]; r[10] = P.wz[i]; r[11] = 0.0;
  }
}

// Leapfrog update of particles [lo, hi) with Cundall local damping; returns the largest squared
// fluctuation displacement since the list build, and (if measuring) the sum of |F|. Copies the
// new x, v and omega into the kinematics records (ForceInputs::kin, unless nullptr) chunk by
// chunk, while they are in L1.
[[gnu::always_inline]] inline void integrate_range_impl(Particles& P, const PairList& pl, const StepConsts& k,
                                                        std::size_t lo, std::size_t hi, bool measure, double* kin,
                                                        double& max_u2, double& force_sum) {
  const double dt = k.dt, alpha = k.alpha;
  const double l00 = k.l[0], l01 = k.l[1], l02 = k.l[2], l10 = k.l[3], l11 = k.l[4], l12 = k.l[5], l20 = k.l[6],
               l21 = k.l[7], l22 = k.l[8];
  const double m00 = k.m[0], m01 = k.m[1], m02 = k.m[2], m10 = k.m[3], m11 = k.m[4], m12 = k.m[5], m20 = k.m[6],
               m21 = k.m[7], m22 = k.m[8];
  double* x = P.x.data(); double* y = P.y.data(); double* z = P.z.data();
  double* vx = P.vx.data(); double* vy = P.vy.data(); double* vz = P.vz.data();
  double* wx = P.wx.data(); double* wy = P.wy.data(); double* wz = P.wz.data();
  const double *fx = P.fx.data(), *fy = P.fy.data(), *fz = P.fz.data();
  const double *tx = P.tx.data(), *ty = P.ty.data(), *tz = P.tz.data();
  const double *im = P.inv_mass.data(), *ii = P.inv_inertia.data();
  const double *rx = pl.ref_x.data(), *ry = pl.ref_y.data(), *rz = pl.ref_z.data();
  // Cundall: each component of the force is reduced by alpha|f| when it does work, increased when
  // it resists motion (sign of f times the mid-step velocity estimate). Written branch-free
  // (sign as a difference of comparisons) so the loop vectorises.
  const auto damp = [alpha](double f, double v, double a_half) {
    const double s = f * (v + a_half);
    const double sgn = static_cast<double>(s > 0.0) - static_cast<double>(s < 0.0);
    return f * (1.0 - alpha * sgn);
  };
  double mu2 = 0.0, fs = 0.0;
  if (measure) {
    for (std::size_t i = lo; i < hi; ++i) fs += std::sqrt(fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]);
  }
  constexpr std::size_t kChunk = 512;
  for (std::size_t c0 = lo; c0 < hi; c0 += kChunk) {
    const std::size_t c1 = std::min(hi, c0 + kChunk);
#pragma omp simd reduction(max : mu2)
    for (std::size_t i = c0; i < c1; ++i) {
      const double hm = 0.5 * dt * im[i], hi2 = 0.5 * dt * ii[i];
      const double nvx = vx[i] + dt * im[i] * damp(fx[i], vx[i], hm * fx[i]);
      const double nvy = vy[i] + dt * im[i] * damp(fy[i], vy[i], hm * fy[i]);
      const double nvz = vz[i] + dt * im[i] * damp(fz[i], vz[i], hm * fz[i]);
      vx[i] = nvx;
      vy[i] = nvy;
      vz[i] = nvz;
      wx[i] += dt * ii[i] * damp(tx[i], wx[i], hi2 * tx[i]);
      wy[i] += dt * ii[i] * damp(ty[i], wy[i], hi2 * ty[i]);
      wz[i] += dt * ii[i] * damp(tz[i], wz[i], hi2 * tz[i]);
      const double xi = x[i], yi = y[i], zi = z[i];
      const double nx = xi + dt * (nvx + l00 * xi + l01 * yi + l02 * zi);
      const double ny = yi + dt * (nvy + l10 * xi + l11 * yi + l12 * zi);
      const double nz = zi + dt * (nvz + l20 * xi + l21 * yi + l22 * zi);
      x[i] = nx;
      y[i] = ny;
      z[i] = nz;
      const double ux = nx - (m00 * rx[i] + m01 * ry[i] + m02 * rz[i]);
      const double uy = ny - (m10 * rx[i] + m11 * ry[i] + m12 * rz[i]);
      const double uz = nz - (m20 * rx[i] + m21 * ry[i] + m22 * rz[i]);
      mu2 = std::max(mu2, ux * ux + uy * uy + uz * uz);
    }
    if (kin != nullptr) write_kin(P, kin, c0, c1);
  }
  max_u2 = mu2;
  force_sum = fs;
}


}  // namespace
}  // namespace pendular::dem::detail
