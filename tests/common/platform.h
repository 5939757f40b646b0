// What a numeric test failure must say about where it ran: the CPU, the instruction sets the
// dispatchers can pick, and the compiler. Header-only so that every test binary can include it.
#pragma once

#include <cpuid.h>

#include <cstring>
#include <string>

namespace pendular::testing {

inline std::string cpu_brand() {
  unsigned regs[12] = {};
  unsigned top = __get_cpuid_max(0x80000000u, nullptr);
  if (top < 0x80000004u) return "unknown CPU";
  for (unsigned k = 0; k < 3; ++k)
    __get_cpuid(0x80000002u + k, &regs[4 * k], &regs[4 * k + 1], &regs[4 * k + 2], &regs[4 * k + 3]);
  char brand[49] = {};
  std::memcpy(brand, regs, 48);
  std::string s(brand);
  const auto b = s.find_first_not_of(' ');
  return b == std::string::npos ? "unknown CPU" : s.substr(b);
}

// One line: "platform: <cpu>; ISA: sse2 avx2 fma avx512f ...; compiler: g++ 12.2.0".
inline std::string platform() {
  std::string isa;
  const auto add = [&](const char* name, bool has) {
    if (has) isa += std::string(isa.empty() ? "" : " ") + name;
  };
  __builtin_cpu_init();
  add("sse2", __builtin_cpu_supports("sse2"));
  add("avx", __builtin_cpu_supports("avx"));
  add("avx2", __builtin_cpu_supports("avx2"));
  add("fma", __builtin_cpu_supports("fma"));
  add("avx512f", __builtin_cpu_supports("avx512f"));
  add("avx512dq", __builtin_cpu_supports("avx512dq"));
  add("avx512vl", __builtin_cpu_supports("avx512vl"));
#if defined(__clang__)
  const std::string compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = std::string("g++ ") + __VERSION__;
#else
  const std::string compiler = "unknown compiler";
#endif
  return "platform: " + cpu_brand() + "; ISA: " + isa + "; compiler: " + compiler;
}

}  // namespace pendular::testing
