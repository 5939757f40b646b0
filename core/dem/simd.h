// Which SIMD lanes a scene's kernels use. Detected once per process; a scene resolves its choice
// at construction and its kernels read only that (no per-call CPU check, no global switch), so
// one process can run the same scene on every instruction set its CPU has and compare the bits.
#pragma once

#include <optional>
#include <string_view>

namespace pendular::dem {

enum class Simd {
  automatic,  // the widest the CPU has, narrowed by PENDULAR_DEM_SIMD=sse2|avx2 if set
  sse2,       // 2 lanes: the x86-64 baseline, every CPU
  avx2,       // 4 lanes (no FMA: products and sums round as in the portable build)
  avx512,     // 8 lanes; needs AVX-512 F, DQ and VL
};

const char* to_string(Simd s) noexcept;
std::optional<Simd> parse_simd(std::string_view name) noexcept;

// Whether this CPU can run the lanes (automatic: always).
bool cpu_supports(Simd s) noexcept;
// What `automatic` means in this process: the widest supported, or PENDULAR_DEM_SIMD when it names
// a supported, narrower set (the environment cannot ask for lanes the CPU lacks).
Simd automatic_simd() noexcept;
// automatic -> automatic_simd(); anything else unchanged.
Simd resolve(Simd s) noexcept;

}  // namespace pendular::dem
