// Value types of the contact law: a scalar double or a GCC vector of W doubles (one pair per
// lane). Every sub-model (dem/law/) is written once over a value type T, and the scalar rows and
// the SIMD lanes of each instruction set instantiate the same expressions.
//
// Internal linkage on purpose: this header is compiled into units built for wider instruction
// sets (force_kernel_avx2.cpp, force_kernel_avx512.cpp). An inline function with external linkage
// would be emitted in each unit, and the linker could keep the AVX copy for every caller; in an
// unnamed namespace each unit keeps its own (tests check the wide units define no weak symbols).
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstdint>

namespace pendular::dem::detail {
namespace {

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
  static bool any(bool m) { return m; }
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
  static bool any(M2 m) { return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0; }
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
  static bool any(M4 m) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0; }
};
#endif

#ifdef __AVX512F__
using D8 = double __attribute__((vector_size(64)));
using M8 = long __attribute__((vector_size(64)));
template <> struct Lanes<D8> {
  static constexpr int kWidth = 8;
  using Mask = M8;
  // maskz with every lane: _mm512_sqrt_pd starts from _mm512_undefined_pd, which GCC 12 flags
  // as maybe-uninitialized; the instruction and its result are the same.
  static D8 sqrt(D8 a) { return _mm512_maskz_sqrt_pd(0xFF, a); }
  static D8 select(M8 m, D8 a, D8 b) { return m ? a : b; }
  static D8 zero() { return D8{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }
  static D8 gather(const double* p, const std::uint32_t* idx) {
    return D8{p[idx[0]], p[idx[1]], p[idx[2]], p[idx[3]], p[idx[4]], p[idx[5]], p[idx[6]], p[idx[7]]};
  }
  static M8 mnot(M8 m) { return ~m; }
  static M8 mask_all(bool b) { return M8{} - static_cast<long>(b); }
  static int bit(M8 m, int l) { return static_cast<int>(m[l] & 1); }
  static bool any(M8 m) {
    const __m512i v = reinterpret_cast<__m512i>(m);
    return _mm512_test_epi64_mask(v, v) != 0;
  }
};
#endif

template <class T> using MaskOf = typename Lanes<T>::Mask;
template <class T> inline constexpr bool kScalar = Lanes<T>::kWidth == 1;

// A 3-vector of lanes.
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
template <class T> inline V3T<T> select(MaskOf<T> m, V3T<T> a, V3T<T> b) {
  return {Lanes<T>::select(m, a.x, b.x), Lanes<T>::select(m, a.y, b.y), Lanes<T>::select(m, a.z, b.z)};
}
template <class T> inline V3T<T> zero3() { return {Lanes<T>::zero(), Lanes<T>::zero(), Lanes<T>::zero()}; }

}  // namespace
}  // namespace pendular::dem::detail
