#include "dem/simd.h"

#include <cstdlib>

namespace pendular::dem {

const char* to_string(Simd s) noexcept {
  switch (s) {
    case Simd::automatic: return "automatic";
    case Simd::sse2: return "sse2";
    case Simd::avx2: return "avx2";
    case Simd::avx512: return "avx512";
  }
  return "?";
}

std::optional<Simd> parse_simd(std::string_view name) noexcept {
  for (Simd s : {Simd::automatic, Simd::sse2, Simd::avx2, Simd::avx512})
    if (name == to_string(s)) return s;
  return std::nullopt;
}

bool cpu_supports(Simd s) noexcept {
  switch (s) {
    case Simd::automatic:
    case Simd::sse2: return true;
    case Simd::avx2: return __builtin_cpu_supports("avx2");
    case Simd::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
  }
  return false;
}

Simd automatic_simd() noexcept {
  static const Simd chosen = [] {
    Simd widest = cpu_supports(Simd::avx512) ? Simd::avx512 : cpu_supports(Simd::avx2) ? Simd::avx2 : Simd::sse2;
    if (const char* e = std::getenv("PENDULAR_DEM_SIMD")) {
      const std::optional<Simd> asked = parse_simd(e);
      if (asked && *asked != Simd::automatic && cpu_supports(*asked) && static_cast<int>(*asked) < static_cast<int>(widest))
        widest = *asked;
    }
    return widest;
  }();
  return chosen;
}

Simd resolve(Simd s) noexcept { return s == Simd::automatic ? automatic_simd() : s; }

}  // namespace pendular::dem
