// FNV-1a 64-bit hash: cache keys and blob checksums (detects any single corrupted byte; not a
// cryptographic hash, which a local cache does not need).
#pragma once

#include <cstddef>
#include <cstdint>

namespace pendular::tables::detail {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
inline constexpr std::uint64_t kFnvPrime = 1099511628211ull;

inline std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

}  // namespace pendular::tables::detail
