// Defines kKernels_<isa>, the KernelTable of the including unit's instruction set, from the unit's
// pass template (pass<Law, kWet, kMeasure>) and integration: one entry per law of law_list.h (dem/law/laws.h),
// in law_index order. Included last by each force_kernel_<isa>.cpp.
#pragma once

#include "dem/kernel_table.h"
#include "dem/law/laws.h"

#define PENDULAR_DEM_DEFINE_KERNEL_TABLE(isa, integrate_fn, reads_records, min_pairs)                        \
  namespace pendular::dem::detail {                                                                          \
  namespace {                                                                                                \
  template <bool kWet, bool kMeasure>                                                                        \
  constexpr auto pass_table() {                                                                              \
    struct Entries {                                                                                         \
      PairPassFn fn[kKernelLaws];                                                                            \
    } e{};                                                                                                   \
    PENDULAR_DEM_KERNEL_TABLE_ENTRIES(kWet, kMeasure)                                                        \
    return e;                                                                                                \
  }                                                                                                          \
  }                                                                                                          \
  constexpr KernelTable make_table_##isa() {                                                                 \
    KernelTable t{};                                                                                         \
    t.simd = Simd::isa;                                                                                      \
    constexpr auto dry = pass_table<false, false>();                                                         \
    constexpr auto wet = pass_table<true, false>();                                                          \
    constexpr auto dry_measure = pass_table<false, true>();                                                  \
    constexpr auto wet_measure = pass_table<true, true>();                                                   \
    for (int i = 0; i < kKernelLaws; ++i) {                                                                  \
      t.dry[i] = dry.fn[i];                                                                                  \
      t.wet[i] = wet.fn[i];                                                                                  \
      t.dry_measure[i] = dry_measure.fn[i];                                                                  \
      t.wet_measure[i] = wet_measure.fn[i];                                                                  \
    }                                                                                                        \
    t.integrate = integrate_fn;                                                                              \
    t.reads_kinematics_records = reads_records;                                                              \
    t.blocked_min_pairs = min_pairs;                                                                         \
    return t;                                                                                                \
  }                                                                                                          \
  const KernelTable kKernels_##isa = make_table_##isa();                                                     \
  }

// e.fn[law_index(C, R)] = &pass<LawType<C, R>, kWet, kMeasure> for every (contact law, rolling model).
#define PENDULAR_DEM_TABLE_ROLL(rname, rtype) \
  e.fn[law_index(C_, RollingModel::rname)] = &pass<LawType<C_, RollingModel::rname>, W_, M_>;
#define PENDULAR_DEM_TABLE_LAW(cname, ...)                 \
  {                                                        \
    constexpr ContactLaw C_ = ContactLaw::cname;           \
    PENDULAR_DEM_ROLLING_MODELS(PENDULAR_DEM_TABLE_ROLL)   \
  }
#define PENDULAR_DEM_KERNEL_TABLE_ENTRIES(wet, measure) \
  {                                             \
    constexpr bool W_ = wet;                    \
    constexpr bool M_ = measure;                \
    PENDULAR_DEM_CONTACT_LAWS(PENDULAR_DEM_TABLE_LAW) \
  }
