// The entry points of one set of table lookup kernels, chosen once per process: AVX2 + FMA on
// CPUs that have both (lookup_avx2.cpp), else the portable ones (lookup_portable.cpp). The two
// sum in other orders and with or without fused multiply-adds: they agree to rounding, not bit
// for bit (tests/core/tables: PortableKernelAgreesWithLookup); one process always uses one set.
#pragma once

#include "tables/bridge_table.h"
#include "tables/table_data.h"

namespace pendular::tables::detail {

struct LookupKernels {
  const char* name;
  BridgeValues (*lookup)(const TableData& t, double r, double ustar, double dstar) noexcept;
  BridgeTable::Force (*force)(const TableData& t, double r, double ustar, double dstar) noexcept;
  bool (*rupture)(const TableData& t, double r, double ustar, double* dstar_rupture) noexcept;
  // All outputs at grid coordinates (gx, gy) and s in [0, 1]; false outside the built cells.
  bool (*outputs)(const TableData& t, double gx, double gy, double s, NodeValues& out) noexcept;
};

extern const LookupKernels kLookupPortable;
#if defined(__x86_64__) && defined(__GNUC__)
extern const LookupKernels kLookupAvx2Fma;
#endif

// The set this process uses (CPU features detected once).
const LookupKernels& lookup_kernels() noexcept;

}  // namespace pendular::tables::detail
