// Pass 1 of the blocked kernel (force_kernel.cpp): the law over lanes of pairs. Included by the
// units force_kernel_sse2.cpp, force_kernel_avx2.cpp and force_kernel_avx512.cpp, each compiled for
// its instruction set: everything here has internal linkage (dem/lanes.h says why).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "capillary/meniscus.h"
#include "dem/kernel_io.h"
#include "dem/lanes.h"
#include "dem/law/laws.h"
#include "dem/packed_pair.h"

namespace pendular::dem::detail {
namespace {

// The springs of W consecutive pairs, x y z per pair in memory (PairState), to and from lanes: W
// = 2 and 4 load and store whole vectors and transpose them in registers (element by element, the
// compiler went through the stack and stalled on store forwarding). Pure data movement.
template <class T>
inline V3T<T> load_springs(const double* p) {
  if constexpr (std::is_same_v<T, double>) {
    return {p[0], p[1], p[2]};
  } else if constexpr (Lanes<T>::kWidth == 2) {
    T a0, a1, a2;  // x0 y0 | z0 x1 | y1 z1
    std::memcpy(&a0, p, sizeof(T)); std::memcpy(&a1, p + 2, sizeof(T)); std::memcpy(&a2, p + 4, sizeof(T));
    using M = typename Lanes<T>::Mask;
    return {__builtin_shuffle(a0, a1, M{0, 3}), __builtin_shuffle(a0, a2, M{1, 2}), __builtin_shuffle(a1, a2, M{0, 3})};
  } else if constexpr (Lanes<T>::kWidth == 8) {
    T a0, a1, a2;  // x0 y0 z0 x1 y1 z1 x2 y2 | z2 x3 y3 z3 x4 y4 z4 x5 | y5 z5 x6 y6 z6 x7 y7 z7
    std::memcpy(&a0, p, sizeof(T)); std::memcpy(&a1, p + 8, sizeof(T)); std::memcpy(&a2, p + 16, sizeof(T));
    using M = typename Lanes<T>::Mask;
    const T x = __builtin_shuffle(__builtin_shuffle(a0, a1, M{0, 3, 6, 9, 12, 15, 0, 0}), a2, M{0, 1, 2, 3, 4, 5, 10, 13});
    const T y = __builtin_shuffle(__builtin_shuffle(a0, a1, M{1, 4, 7, 10, 13, 0, 0, 0}), a2, M{0, 1, 2, 3, 4, 8, 11, 14});
    const T z = __builtin_shuffle(__builtin_shuffle(a0, a1, M{2, 5, 8, 11, 14, 0, 0, 0}), a2, M{0, 1, 2, 3, 4, 9, 12, 15});
    return {x, y, z};
  } else {
    T a0, a1, a2;  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
    std::memcpy(&a0, p, sizeof(T)); std::memcpy(&a1, p + 4, sizeof(T)); std::memcpy(&a2, p + 8, sizeof(T));
    using M = typename Lanes<T>::Mask;
    const T x = __builtin_shuffle(__builtin_shuffle(a0, a1, M{0, 3, 6, 7}), a2, M{0, 1, 2, 5});
    const T y = __builtin_shuffle(__builtin_shuffle(a0, a1, M{1, 4, 7, 7}), a2, M{0, 1, 2, 6});
    const T z = __builtin_shuffle(__builtin_shuffle(a0, a1, M{2, 5, 5, 5}), a2, M{0, 1, 4, 7});
    return {x, y, z};
  }
}
template <class T>
inline void store_springs(double* p, const V3T<T>& f) {
  if constexpr (std::is_same_v<T, double>) {
    p[0] = f.x; p[1] = f.y; p[2] = f.z;
  } else if constexpr (Lanes<T>::kWidth == 2) {
    using M = typename Lanes<T>::Mask;
    const T a0 = __builtin_shuffle(f.x, f.y, M{0, 2}), a1 = __builtin_shuffle(f.z, f.x, M{0, 3}),
            a2 = __builtin_shuffle(f.y, f.z, M{1, 3});
    std::memcpy(p, &a0, sizeof(T)); std::memcpy(p + 2, &a1, sizeof(T)); std::memcpy(p + 4, &a2, sizeof(T));
  } else if constexpr (Lanes<T>::kWidth == 8) {
    using M = typename Lanes<T>::Mask;
    const T a0 = __builtin_shuffle(__builtin_shuffle(f.x, f.y, M{0, 8, 0, 1, 9, 0, 2, 10}), f.z, M{0, 1, 8, 3, 4, 9, 6, 7});
    const T a1 = __builtin_shuffle(__builtin_shuffle(f.x, f.y, M{0, 3, 11, 0, 4, 12, 0, 5}), f.z, M{10, 1, 2, 11, 4, 5, 12, 7});
    const T a2 = __builtin_shuffle(__builtin_shuffle(f.x, f.y, M{13, 0, 6, 14, 0, 7, 15, 0}), f.z, M{0, 13, 2, 3, 14, 5, 6, 15});
    std::memcpy(p, &a0, sizeof(T)); std::memcpy(p + 8, &a1, sizeof(T)); std::memcpy(p + 16, &a2, sizeof(T));
  } else {
    using M = typename Lanes<T>::Mask;
    const T a0 = __builtin_shuffle(__builtin_shuffle(f.x, f.y, M{0, 4, 0, 1}), f.z, M{0, 1, 4, 3});
    const T a1 = __builtin_shuffle(__builtin_shuffle(f.y, f.z, M{1, 5, 1, 2}), f.x, M{0, 1, 6, 3});
    const T a2 = __builtin_shuffle(__builtin_shuffle(f.z, f.x, M{2, 7, 2, 3}), f.y, M{0, 1, 7, 3});
    std::memcpy(p, &a0, sizeof(T)); std::memcpy(p + 4, &a1, sizeof(T)); std::memcpy(p + 8, &a2, sizeof(T));
  }
}

// Four consecutive doubles at kin + kKinStride * idx[l] + off for each lane l, transposed into
// four lane vectors (a, b, c, e): one vector load per lane instead of one scalar load per field.
// Only the AVX-512 unit reads the records (pair_lanes with kKin), with 8 and 4 lanes.
template <class T>
[[gnu::always_inline]] inline void kin_rows(const double* kin, const std::uint32_t* idx, int off, T& a, T& b, T& c,
                                            T& e) {
  static_assert(Lanes<T>::kWidth == 4 || Lanes<T>::kWidth == 8, "records are read by 4- and 8-lane code only");
  if constexpr (Lanes<T>::kWidth == 4) {
#ifdef __AVX2__
    const __m256d r0 = _mm256_load_pd(kin + kKinStride * idx[0] + off);
    const __m256d r1 = _mm256_load_pd(kin + kKinStride * idx[1] + off);
    const __m256d r2 = _mm256_load_pd(kin + kKinStride * idx[2] + off);
    const __m256d r3 = _mm256_load_pd(kin + kKinStride * idx[3] + off);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // a0 a1 c0 c1 | b0 b1 e0 e1
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    a = T(_mm256_permute2f128_pd(t0, t2, 0x20)); c = T(_mm256_permute2f128_pd(t0, t2, 0x31));
    b = T(_mm256_permute2f128_pd(t1, t3, 0x20)); e = T(_mm256_permute2f128_pd(t1, t3, 0x31));
#endif
  } else {
#ifdef __AVX512F__
    // Rows l and l + 4 share a register: 8 loads of 4, then two rounds of two-source shuffles
    // (GCC's vector builtins: the intrinsics start from _mm512_undefined_pd, which GCC 12 flags).
    using M = typename Lanes<T>::Mask;
    T r[4];
    for (int l = 0; l < 4; ++l) {
      D4 lo4, hi4;
      std::memcpy(&lo4, kin + kKinStride * idx[l] + off, sizeof(D4));
      std::memcpy(&hi4, kin + kKinStride * idx[l + 4] + off, sizeof(D4));
      r[l] = __builtin_shufflevector(lo4, hi4, 0, 1, 2, 3, 4, 5, 6, 7);
    }
    // r[l] = a_l b_l c_l e_l | a_l+4 b_l+4 c_l+4 e_l+4; t0 = a0 a1 c0 c1 a4 a5 c4 c5, t2 = a2 a3 c2
    // c3 a6 a7 c6 c7 (t1, t3 the same for b, e)
    const M lo{0, 8, 2, 10, 4, 12, 6, 14}, hi{1, 9, 3, 11, 5, 13, 7, 15};
    const T t0 = __builtin_shuffle(r[0], r[1], lo), t1 = __builtin_shuffle(r[0], r[1], hi);
    const T t2 = __builtin_shuffle(r[2], r[3], lo), t3 = __builtin_shuffle(r[2], r[3], hi);
    const M first{0, 1, 8, 9, 4, 5, 12, 13}, second{2, 3, 10, 11, 6, 7, 14, 15};
    a = __builtin_shuffle(t0, t2, first); c = __builtin_shuffle(t0, t2, second);
    b = __builtin_shuffle(t1, t3, first); e = __builtin_shuffle(t1, t3, second);
#endif
  }
}

// W consecutive doubles at p from the lanes of v (one store).
template <class T>
inline void store_lane(double* p, T v) {
  if constexpr (std::is_same_v<T, double>) {
    *p = v;
  } else {
    std::memcpy(p, &v, sizeof(T));
  }
}

// Pairs [q, q + width) of the block, k = q - q0 their buffer slot: the geometry
// (law/geometry.h) and the law (law/law.h) over lanes, the very templates the scalar rows run
// with T = double; the contact test is a select (a pair apart is computed, then zeroed).
// kWet (in.capillary set): a contact whose BridgeCache holds its contact bridge gets the capillary
// force here too, as the scalar kernel's f + (force_n / dist) d; every pair that needs the full
// capillary law (a contact not cached yet, a pair apart holding a meniscus, or any pair apart in
// all_admissible) is appended to b.slow for the capillary pass, without a branch.
// kMeasure: the pairs' terms of the measuring sums to b.terms as well (MeasureTerms: the scalar
// rows' expressions, selected to zero for a pair apart).
// kKin: the particles come from the kinematics records (in.kin; the AVX-512 lanes), else from
// the arrays, one scalar load per lane and field (the AVX2 and SSE2 lanes, where the records did
// not pay for their upkeep: measured, docs/dem.md); with kKin the pair constants are computed
// from the records too, else read from the pair list's caches.
template <class Law, class T, bool kWet = false, bool kKin = false, bool kMeasure = false>
[[gnu::always_inline]] inline void pair_lanes(const ForceInputs& in, std::uint32_t q, std::uint32_t k, PairBuffer& b) {
  using L = Lanes<T>;
  constexpr int W = L::kWidth;
  constexpr bool kRolling = Law::RollingModel::kActive;
  static_assert(sizeof(PairState) == 3 * sizeof(double) && sizeof(RollingState) == 3 * sizeof(double),
                "the springs are loaded as arrays of x y z");
  std::uint32_t jj[W], ii[W], cc[W];
  for (int l = 0; l < W; ++l) {
    const std::uint32_t pk = in.packed[q + l];
    jj[l] = pk & kPackedIndexMask;
    cc[l] = pk >> kPackedIndexBits;
    ii[l] = in.owner[q + l];
  }
  T xi, yi, zi, ri, xj, yj, zj, rj, vxi, vyi, vzi, imi, vxj, vyj, vzj, imj, wxi, wyi, wzi, pdi, wxj, wyj, wzj, pdj;
  if constexpr (kKin) {
    kin_rows<T>(in.kin, ii, 0, xi, yi, zi, ri);
    kin_rows<T>(in.kin, jj, 0, xj, yj, zj, rj);
    kin_rows<T>(in.kin, ii, 4, vxi, vyi, vzi, imi);
    kin_rows<T>(in.kin, jj, 4, vxj, vyj, vzj, imj);
    kin_rows<T>(in.kin, ii, 8, wxi, wyi, wzi, pdi);
    kin_rows<T>(in.kin, jj, 8, wxj, wyj, wzj, pdj);
  } else {
    const auto gi = [&](const double* p) { return L::gather(p, ii); };
    const auto gj = [&](const double* p) { return L::gather(p, jj); };
    xi = gi(in.x); yi = gi(in.y); zi = gi(in.z); ri = gi(in.radius);
    xj = gj(in.x); yj = gj(in.y); zj = gj(in.z); rj = gj(in.radius);
    vxi = gi(in.vx); vyi = gi(in.vy); vzi = gi(in.vz);
    vxj = gj(in.vx); vyj = gj(in.vy); vzj = gj(in.vz);
    wxi = gi(in.wx); wyi = gi(in.wy); wzi = gi(in.wz);
    wxj = gj(in.wx); wyj = gj(in.wy); wzj = gj(in.wz);
    if constexpr (Law::kNeedsMass) {
      if (in.reduced_mass == nullptr) {
        imi = gi(in.inv_mass);
        imj = gj(in.inv_mass);
      }
    }
  }
  (void)pdi; (void)pdj; (void)imi; (void)imj;
  const V3T<T> d{xj - xi + L::gather(in.shift_x, cc), yj - yi + L::gather(in.shift_y, cc),
                 zj - zi + L::gather(in.shift_z, cc)};
  const T r2 = dot(d, d);
  const T rs = ri + rj;
  const auto contact = r2 < rs * rs;
  const T dist = L::sqrt(r2);
  const double* l = in.l;
  const V3T<T> affine{l[0] * d.x + l[1] * d.y + l[2] * d.z, l[3] * d.x + l[4] * d.y + l[5] * d.z,
                      l[6] * d.x + l[7] * d.y + l[8] * d.z};
  Contact<T> g = make_contact<T>(d, dist, ri, rj, V3T<T>{vxj - vxi, vyj - vyi, vzj - vzi}, affine,
                                       V3T<T>{wxi, wyi, wzi}, V3T<T>{wxj, wyj, wzj});
  g.live = contact;
  // The pair's cached constants (law.h's PairConsts; the same values the law would compute).
  const auto pair_const = [&](const double* a) {
    T v;
    if constexpr (W == 1) {
      v = a[q];
    } else {
      std::memcpy(&v, a + q, sizeof(T));
    }
    return v;
  };
  PairConsts<T> c{L::zero(), L::zero(), L::zero()};
  if constexpr (kKin) {
    // The records hold both radii and inverse masses: the constants are computed here instead of
    // read (the same expressions as the caches', so the same bits), which takes up to two streams
    // of pair arrays off the step (law.h's PairConsts; measured in docs/dem.md).
    if constexpr (Law::kNeedsMass || Law::kCachesRollingDamping) c.meff = 1.0 / (imi + imj);
    if constexpr (Law::kNeedsReducedRadius) c.reduced_radius = reduced_radius(ri, rj);
    if constexpr (Law::kCachesRollingDamping) c.rolling_damping = Law::cached_rolling_damping(in.params, ri, rj, c);
  } else {
    if constexpr (Law::kNeedsMass) c.meff = in.reduced_mass != nullptr ? pair_const(in.reduced_mass) : 1.0 / (imi + imj);
    if constexpr (Law::kNeedsReducedRadius) c.reduced_radius = pair_const(in.reduced_radius);
    if constexpr (Law::kCachesRollingDamping) c.rolling_damping = pair_const(in.rolling_damping);
  }
  double* st = &in.state[0].shear_force_n.x;  // PairState is exactly one V3
  V3T<T> fs = load_springs<T>(st + 3 * q);
  V3T<T> fr = zero3<T>();
  [[maybe_unused]] double* rst = nullptr;
  if constexpr (kRolling) {
    rst = &in.rolling[0].spring_n.x;  // RollingState is exactly one V3
    fr = load_springs<T>(rst + 3 * q);
  }
  const PairOut<T> po = Law::apply(in.params, g, c, in.dt_s, fs, fr);
  const V3T<T> zero = zero3<T>();
  fs = select<T>(contact, fs, zero);
  V3T<T> fo = select<T>(contact, po.force_on_1, zero);
  const V3T<T> to = select<T>(contact, po.n_cross_ft, zero);
  if constexpr (kWet) {
    // BridgeCache::contact_force_n and Meniscus::present of each lane.
    T cf;
    typename L::Mask present;
    if constexpr (W == 1) {
      cf = in.bridge[q].contact_force_n;
      present = in.meniscus[q].present;
    } else {
      for (int m = 0; m < W; ++m) {
        cf[m] = in.bridge[q + m].contact_force_n;
        present[m] = in.meniscus[q + m].present ? -1 : 0;
      }
    }
    const auto cached = contact & (cf >= 0.0);
    const T s = L::select(cached, cf / dist, L::zero());
    if constexpr (kMeasure) {  // the cached bridge's terms (zero for the others: the capillary pass fills the slow ones)
      const V3T<T> fc = s * d;
      MeasureTerms& m = *b.terms;
      const T t[9] = {fc.x * d.x, fc.x * d.y, fc.x * d.z, fc.y * d.x, fc.y * d.y, fc.y * d.z, fc.z * d.x, fc.z * d.y, fc.z * d.z};
      for (int e = 0; e < 9; ++e) store_lane<T>(m.capillary[e] + k, t[e]);  // e, not c: c is the PairConsts
      store_lane<T>(m.meniscus + k, L::select(cached, L::zero() + 1.0, L::zero()));
    }
    fo = fo + s * d;
    const auto apart = L::mnot(contact);
    const auto slow = (contact & (cf < 0.0)) | (apart & (present | L::mask_all(in.lookup_apart)));
    for (int m = 0; m < W; ++m) {
      b.slow[b.nslow] = q + static_cast<std::uint32_t>(m);
      b.nslow += static_cast<std::uint32_t>(L::bit(slow, m));
    }
  }
  if constexpr (kMeasure) {
    // The contact's terms, as the scalar rows form them (force_kernel.cpp's rows<Law, true, kWet>):
    // f (x) d, kn d_a^4 / r2, |f|, the springs' energy with the updated springs.
    MeasureTerms& m = *b.terms;
    const V3T<T> f = select<T>(contact, po.force_on_1, zero);
    const T t[9] = {f.x * d.x, f.x * d.y, f.x * d.z, f.y * d.x, f.y * d.y, f.y * d.z, f.z * d.x, f.z * d.y, f.z * d.z};
    for (int e = 0; e < 9; ++e) store_lane<T>(m.moment[e] + k, t[e]);
    const T kn = Law::servo_stiffness(in.params, ri, rj, g.overlap);
    const T inv_r2 = 1.0 / r2;
    store_lane<T>(m.stiffness[0] + k, L::select(contact, kn * d.x * d.x * d.x * d.x * inv_r2, L::zero()));
    store_lane<T>(m.stiffness[1] + k, L::select(contact, kn * d.y * d.y * d.y * d.y * inv_r2, L::zero()));
    store_lane<T>(m.stiffness[2] + k, L::select(contact, kn * d.z * d.z * d.z * d.z * inv_r2, L::zero()));
    store_lane<T>(m.force + k, L::sqrt(dot(f, f)));
    store_lane<T>(m.energy + k, L::select(contact, Law::elastic_energy(in.params, ri, rj, g.overlap, fs, fr), L::zero()));
    store_lane<T>(m.contact + k, L::select(contact, L::zero() + 1.0, L::zero()));
  }
  store_springs<T>(st + 3 * q, fs);
  // Without rolling, b.t* holds n x f_t (pass 2 scales it by each radius). With rolling, b.t* and
  // b.m* hold the torques on i and on j themselves, r_i n x f_t + M and r_j n x f_t - M (the scalar
  // rows' expressions): formed here over the lanes, so that pass 2 adds them without a multiply.
  // A pair apart gets +0 in both (to and m are +0).
  V3T<T> ti = to;
  [[maybe_unused]] V3T<T> tj = zero;
  if constexpr (kRolling) {
    store_springs<T>(rst + 3 * q, select<T>(contact, fr, zero));
    const V3T<T> m = select<T>(contact, po.rolling_on_1, zero);
    ti = ri * to + m;
    tj = rj * to - m;
  }
  if constexpr (W == 1) {
    b.fx[k] = fo.x; b.fy[k] = fo.y; b.fz[k] = fo.z;
    b.tx[k] = ti.x; b.ty[k] = ti.y; b.tz[k] = ti.z;
    if constexpr (kRolling) {
      b.mx[k] = tj.x; b.my[k] = tj.y; b.mz[k] = tj.z;
    }
  }
  if constexpr (W > 1) {
    std::memcpy(b.fx + k, &fo.x, sizeof(T)); std::memcpy(b.fy + k, &fo.y, sizeof(T));
    std::memcpy(b.fz + k, &fo.z, sizeof(T)); std::memcpy(b.tx + k, &ti.x, sizeof(T));
    std::memcpy(b.ty + k, &ti.y, sizeof(T)); std::memcpy(b.tz + k, &ti.z, sizeof(T));
    if constexpr (kRolling) {
      std::memcpy(b.mx + k, &tj.x, sizeof(T)); std::memcpy(b.my + k, &tj.y, sizeof(T));
      std::memcpy(b.mz + k, &tj.z, sizeof(T));
    }
  }
}

}  // namespace
}  // namespace pendular::dem::detail
