// Little-endian byte writer and bounds-checked reader for the versioned binary states (scene states,
// prepared samples), and the FNV-1a 64 checksum that ends each blob (it detects any corrupted byte;
// a local cache needs no cryptographic hash).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tables/fnv.h"

namespace pendular::dem::bytes {

// The same FNV-1a 64 as the tables' blobs (tables/fnv.h), one definition.
using tables::detail::fnv1a64;
using tables::detail::kFnvOffset;

struct Writer {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void flag(bool v) { u8(v ? 1 : 0); }
  void str(const std::string& s) {
    u64(s.size());
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const char* magic, std::size_t n) { b.insert(b.end(), magic, magic + n); }
  // Ends the blob: the checksum of every byte before it.
  std::vector<std::uint8_t> finish() {
    u64(fnv1a64(b.data(), b.size()));
    return std::move(b);
  }
};

// After any failed read every read returns 0 and ok stays false; `count` refuses a length that the
// remaining bytes cannot hold (so a damaged length never allocates wildly).
struct Reader {
  const std::uint8_t* p = nullptr;
  std::size_t n = 0, pos = 0;
  bool ok = true;
  bool need(std::size_t k) {
    if (!ok || n - pos < k) ok = false;
    return ok;
  }
  std::uint8_t u8() { return need(1) ? p[pos++] : 0; }
  bool flag() {
    const std::uint8_t v = u8();
    if (v > 1) ok = false;
    return v == 1;
  }
  std::uint32_t u32() {
    if (!need(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[pos++]) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    if (!need(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[pos++]) << (8 * i);
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  float f32() { return std::bit_cast<float>(u32()); }
  // A length of elements of `bytes_each` bytes that the rest of the blob can hold.
  std::size_t count(std::size_t bytes_each) {
    const std::uint64_t k = u64();
    if (!ok || bytes_each == 0 || k > (n - pos) / bytes_each) {
      ok = false;
      return 0;
    }
    return static_cast<std::size_t>(k);
  }
  std::string str() {
    const std::size_t k = count(1);
    if (!ok) return {};
    std::string s(reinterpret_cast<const char*>(p + pos), k);
    pos += k;
    return s;
  }
  bool magic(const char* m, std::size_t k) {
    if (!need(k) || std::memcmp(p + pos, m, k) != 0) return ok = false;
    pos += k;
    return true;
  }
};

// Splits a blob into its body and checks the checksum at its end: false when it is too short or
// the checksum does not match.
inline bool checked_body(const std::uint8_t* data, std::size_t size, Reader* body) {
  if (data == nullptr || size < 8) return false;
  std::uint64_t stored = 0;
  for (int i = 0; i < 8; ++i) stored |= static_cast<std::uint64_t>(data[size - 8 + i]) << (8 * i);
  if (fnv1a64(data, size - 8) != stored) return false;
  *body = Reader{data, size - 8, 0, true};
  return true;
}

}  // namespace pendular::dem::bytes
