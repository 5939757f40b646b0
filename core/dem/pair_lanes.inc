// Pass 1 of the blocked dry kernel (force_kernel.cpp): the law over lanes of pairs. Included by
// force_kernel.cpp (SSE2 lanes, the portable build) and force_kernel_avx2.cpp (AVX2 lanes, chosen
// at run time): everything here has internal linkage, so that no AVX2-compiled inline function
// can stand in for the portable one at link time.
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "dem/contact_law.h"
#include "dem/force_kernel.h"
#include "dem/pair_list.h"

namespace pendular::dem::detail {
namespace {

// Lane types for pass 1: T = double (scalar tail) or a GCC vector of W doubles. The law's
// arithmetic is written once over T, in the scalar kernel's exact order of operations.
using D2 = double __attribute__((vector_size(16)));
using M2 = long __attribute__((vector_size(16)));

template <class T> struct Lanes;
template <> struct Lanes<double> {
  static constexpr int kWidth = 1;
  using Mask = bool;
  static double sqrt(double a) { return std::sqrt(a); }
  static double select(bool m, double a, double b) { return m ? a : b; }
  static double zero() { return 0.0; }
  static double gather(const double* p, const std::uint32_t* idx) { return p[idx[0]]; }
  static bool mnot(bool m) { return !m; }
  static bool mask_all(bool b) { return b; }
  static int bit(bool m, int) { return m ? 1 : 0; }
};
template <> struct Lanes<D2> {
  static constexpr int kWidth = 2;
  using Mask = M2;
  static D2 sqrt(D2 a) { return _mm_sqrt_pd(a); }
  static D2 select(M2 m, D2 a, D2 b) { return m ? a : b; }
  static D2 zero() { return D2{0.0, 0.0}; }
  static D2 gather(const double* p, const std::uint32_t* idx) { return D2{p[idx[0]], p[idx[1]]}; }
  static M2 mnot(M2 m) { return ~m; }
  static M2 mask_all(bool b) { return M2{} - static_cast<long>(b); }
  static int bit(M2 m, int l) { return static_cast<int>(m[l] & 1); }
};

#ifdef __AVX2__
using D4 = double __attribute__((vector_size(32)));
using M4 = long __attribute__((vector_size(32)));
template <> struct Lanes<D4> {
  static constexpr int kWidth = 4;
  using Mask = M4;
  static D4 sqrt(D4 a) { return _mm256_sqrt_pd(a); }
  static D4 select(M4 m, D4 a, D4 b) { return m ? a : b; }
  static D4 zero() { return D4{0.0, 0.0, 0.0, 0.0}; }
  static D4 gather(const double* p, const std::uint32_t* idx) {
    return D4{p[idx[0]], p[idx[1]], p[idx[2]], p[idx[3]]};
  }
  static M4 mnot(M4 m) { return ~m; }
  static M4 mask_all(bool b) { return M4{} - static_cast<long>(b); }
  static int bit(M4 m, int l) { return static_cast<int>(m[l] & 1); }
};
#endif

template <class T>
struct V3T {
  T x, y, z;
};
template <class T> inline V3T<T> operator+(V3T<T> a, V3T<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> inline V3T<T> operator-(V3T<T> a, V3T<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T, class S> inline V3T<T> operator*(S s, V3T<T> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> inline T dot(V3T<T> a, V3T<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> inline V3T<T> cross(V3T<T> a, V3T<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> inline V3T<T> select(typename Lanes<T>::Mask m, V3T<T> a, V3T<T> b) {
  return {Lanes<T>::select(m, a.x, b.x), Lanes<T>::select(m, a.y, b.y), Lanes<T>::select(m, a.z, b.z)};
}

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
  } else {
    using M = typename Lanes<T>::Mask;
    const T a0 = __builtin_shuffle(__builtin_shuffle(f.x, f.y, M{0, 4, 0, 1}), f.z, M{0, 1, 4, 3});
    const T a1 = __builtin_shuffle(__builtin_shuffle(f.y, f.z, M{1, 5, 1, 2}), f.x, M{0, 1, 6, 3});
    const T a2 = __builtin_shuffle(__builtin_shuffle(f.z, f.x, M{2, 7, 2, 3}), f.y, M{0, 1, 7, 3});
    std::memcpy(p, &a0, sizeof(T)); std::memcpy(p + 4, &a1, sizeof(T)); std::memcpy(p + 8, &a2, sizeof(T));
  }
}

// Pairs [q, q + width) of the block, k = q - q0 their buffer slot. make_geometry,
// FrictionalLaw::apply and CoulombSlider::update term for term; the contact test and the Coulomb
// cap are selects (the cap's division runs for every lane; its result is used only when sliding).
// kWet (in.capillary set): a contact whose BridgeCache holds its contact bridge gets the capillary
// force here too, as the scalar kernel's f + (force_n / dist) d; every pair that needs the full
// capillary law (a contact not cached yet, a pair apart holding a meniscus, or any pair apart in
// all_admissible) is appended to b.slow for the capillary pass, without a branch.
template <class Law, class T, bool kWet = false>
[[gnu::always_inline]] inline void pair_lanes(const ForceInputs& in, std::uint32_t q, std::uint32_t k, PairBuffer& b) {
  using L = Lanes<T>;
  constexpr int W = L::kWidth;
  std::uint32_t jj[W], ii[W], cc[W];
  for (int l = 0; l < W; ++l) {
    const std::uint32_t pk = in.packed[q + l];
    jj[l] = pk & PairList::kIndexMask;
    cc[l] = pk >> PairList::kIndexBits;
    ii[l] = in.owner[q + l];
  }
  const auto gi = [&](const double* p) { return L::gather(p, ii); };
  const auto gj = [&](const double* p) { return L::gather(p, jj); };
  const V3T<T> d{gj(in.x) - gi(in.x) + L::gather(in.shift_x, cc), gj(in.y) - gi(in.y) + L::gather(in.shift_y, cc),
                 gj(in.z) - gi(in.z) + L::gather(in.shift_z, cc)};
  const T r2 = dot(d, d);
  const T ri = gi(in.radius), rj = gj(in.radius), rs = ri + rj;
  const auto contact = r2 < rs * rs;
  const T dist = L::sqrt(r2);
  const double* l = in.l;
  const V3T<T> affine{l[0] * d.x + l[1] * d.y + l[2] * d.z, l[3] * d.x + l[4] * d.y + l[5] * d.z,
                      l[6] * d.x + l[7] * d.y + l[8] * d.z};
  const V3T<T> dv{gj(in.vx) - gi(in.vx), gj(in.vy) - gi(in.vy), gj(in.vz) - gi(in.vz)};
  const V3T<T> w1{gi(in.wx), gi(in.wy), gi(in.wz)}, w2{gj(in.wx), gj(in.wy), gj(in.wz)};
  // make_geometry
  const V3T<T> translational = dv + affine;
  const T along = dot(translational, d);
  const V3T<T> spin = cross(ri * w1 + rj * w2, d);
  const T inv = 1.0 / dist;
  const V3T<T> normal = inv * d;
  const T overlap = ri + rj - dist;
  const V3T<T> relative_velocity = translational - inv * spin;
  const T normal_velocity = along * inv;
  // FrictionalLaw::apply
  const LawParams& p = in.params;
  T kn, ks, meff;
  if constexpr (std::is_same_v<Law, PaperLaw>) {
    kn = 2.0 * p.young_pa * ri * rj / (ri + rj);
    ks = p.stiffness_ratio * kn;
  } else {
    kn = L::zero() + p.kn_n_per_m;
    ks = L::zero() + p.stiffness_ratio * p.kn_n_per_m;
  }
  T fn;
  V3T<T> damping;
  const V3T<T> vt = relative_velocity - normal_velocity * normal;
  if constexpr (Law::DampingModel::kActive) {
    if (in.reduced_mass != nullptr) {  // the same value, computed at the list build
      if constexpr (W == 1) {
        meff = in.reduced_mass[q];
      } else {
        std::memcpy(&meff, in.reduced_mass + q, sizeof(T));
      }
    } else {
      meff = 1.0 / (gi(in.inv_mass) + gj(in.inv_mass));
    }
    fn = kn * overlap + -p.gamma_n_per_s * meff * normal_velocity;
    damping = (p.gamma_t_per_s * meff) * vt;
  } else {
    fn = kn * overlap + 0.0;
    damping = {L::zero(), L::zero(), L::zero()};
  }
  // CoulombSlider::update
  double* st = &in.state[0].shear_force_n.x;  // PairState is exactly one V3
  V3T<T> fs = load_springs<T>(st + 3 * q);
  const T fsn = dot(fs, normal);
  const T factor = 1.0 + 0.5 * fsn * fsn / (dot(fs, fs) + 1e-300);
  fs = factor * (fs - fsn * normal);
  fs = fs + (ks * in.dt_s) * vt;
  V3T<T> ft = fs + damping;
  const T limit = p.friction_coefficient * L::select(fn > 0.0, fn, L::zero());
  const T ft2 = dot(ft, ft);
  const auto slide = ft2 > limit * limit;
  const T scale = limit / L::sqrt(ft2);
  ft = select<T>(slide, scale * ft, ft);
  fs = select<T>(slide, ft - damping, fs);
  const V3T<T> f = ft - fn * normal;
  const V3T<T> t = cross(normal, ft);
  const V3T<T> zero{L::zero(), L::zero(), L::zero()};
  fs = select<T>(contact, fs, zero);
  V3T<T> fo = select<T>(contact, f, zero);
  const V3T<T> to = select<T>(contact, t, zero);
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
    fo = fo + s * d;
    const auto apart = L::mnot(contact);
    const auto slow = (contact & (cf < 0.0)) | (apart & (present | L::mask_all(in.lookup_apart)));
    for (int m = 0; m < W; ++m) {
      b.slow[b.nslow] = q + static_cast<std::uint32_t>(m);
      b.nslow += static_cast<std::uint32_t>(L::bit(slow, m));
    }
  }
  store_springs<T>(st + 3 * q, fs);
  if constexpr (W == 1) {
    b.fx[k] = fo.x; b.fy[k] = fo.y; b.fz[k] = fo.z;
    b.tx[k] = to.x; b.ty[k] = to.y; b.tz[k] = to.z;
  }
  if constexpr (W > 1) {
    std::memcpy(b.fx + k, &fo.x, sizeof(T)); std::memcpy(b.fy + k, &fo.y, sizeof(T));
    std::memcpy(b.fz + k, &fo.z, sizeof(T)); std::memcpy(b.tx + k, &to.x, sizeof(T));
    std::memcpy(b.ty + k, &to.y, sizeof(T)); std::memcpy(b.tz + k, &to.z, sizeof(T));
  }
}


}  // namespace
}  // namespace pendular::dem::detail
