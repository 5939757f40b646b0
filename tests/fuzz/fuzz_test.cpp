// Bounded fuzz runs, part of the test suite: a few thousand deterministic inputs per target, each
// within a per-input deadline, asserting no crash, no hang, no INTERNAL/UNKNOWN answer to an input
// fault, no NaN in an OK answer and no spec that passes validation and fails in the worker.
// Findings already reported to another module's owner are counted apart ("known") and printed.
// The long run is bench/fuzz (docs/fuzz.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "driver.h"
#include "targets.h"

namespace {

using pendular::fuzz::Report;

void expect_clean(const Report& r, std::uint64_t n) {
  std::printf("%s\n", pendular::fuzz::summary_line(r).c_str());
  for (const auto& k : r.known_findings) std::printf("  known: %s\n", k.c_str());
  std::string findings;
  for (const auto& f : r.findings) findings += "\n  " + f;
  EXPECT_EQ(r.inputs, n) << findings;
  EXPECT_EQ(r.crashes, 0u) << findings;
  EXPECT_EQ(r.hangs, 0u) << findings;
  EXPECT_EQ(r.bad, 0u) << findings;
  // The run reached both sides: some inputs were valid and some were input faults.
  EXPECT_GT(r.accepted, 0u);
  EXPECT_GT(r.rejected, 0u);
}

TEST(Fuzz, TableDeserialize) {
  const std::uint64_t n = 4000;
  expect_clean(pendular::fuzz::run_target("table_deserialize", pendular::fuzz::make_table_deserialize_target, 1, n, 10),
               n);
}

TEST(Fuzz, SpecJsonPath) {
  const std::uint64_t n = 3000;
  expect_clean(pendular::fuzz::run_target("spec_json", pendular::fuzz::make_spec_json_target, 1, n, 10), n);
}

TEST(Fuzz, RpcHandlers) {
  const std::uint64_t n = 2000;
  expect_clean(pendular::fuzz::run_target("rpc", pendular::fuzz::make_rpc_target, 1, n, 90), n);
}

}  // namespace
