// Shared tables for the tests: built once per test binary (the builds are deterministic).
#pragma once

#include <gtest/gtest.h>

#include "tables/table.h"

namespace pendular::tables::test {

// The paper's scene (Section 3.1 / issue 4): theta = 20 deg, R in [0.0145, 0.0435] mm,
// u_c = 20 kPa, gamma = 0.073 N/m.
inline TableSpec paper_scene(double acc = 1e-4) {
  TableSpec s;
  s.theta_deg = 20;
  s.rmin_m = 0.0145e-3;
  s.rmax_m = 0.0435e-3;
  s.suctions_pa = {20e3};
  s.rel_accuracy = acc;
  return s;
}

inline const BridgeTable& scene_table() {
  static const BridgeTable t = [] {
    auto b = BridgeTable::build(paper_scene(), 2);
    if (!b) throw std::runtime_error("scene build failed");
    return *b;
  }();
  return t;
}

}  // namespace pendular::tables::test
