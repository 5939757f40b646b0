// The scene the wet tests run on: the paper's (Section 3.1) theta = 20 deg, R in [0.0145, 0.0435]
// mm, u_c = 20 kPa, gamma = 0.073 N/m, so u* in [3.97, 11.9], r in [1, 3]. Built once per binary.
#pragma once

#include <memory>
#include <stdexcept>

#include "tables/table.h"
#include "capillary/capillary_params.h"

namespace pendular::capillary::test {

inline constexpr double kTheta = 20, kSuction = 20e3, kGamma = 0.073;
inline constexpr double kRmin = 0.0145e-3, kRmax = 0.0435e-3;

inline const tables::BridgeTable& scene_table() {
  static const tables::BridgeTable t = [] {
    tables::TableSpec s;
    s.theta_deg = kTheta;
    s.rmin_m = kRmin;
    s.rmax_m = kRmax;
    s.suctions_pa = {kSuction};
    s.gamma_n_per_m = kGamma;
    s.rel_accuracy = 1e-4;
    auto b = tables::BridgeTable::build(s, 2);
    if (!b) throw std::runtime_error("wet test table: build failed");
    return *b;
  }();
  return t;
}

inline CapillaryParams params(MeniscusMode mode = kDefaultMeniscusMode) {
  return CapillaryParams{kSuction, kGamma, kTheta, mode, {std::shared_ptr<const tables::BridgeTable>{}, &scene_table()}};
}

// A wide grading at low suction: R in [5.27, 52.7] um (Dmax/Dmin = 10), u_c = 1 kPa, so u* in
// [0.072, 0.72]: pairs of radius ratio beyond about 5 have no admissible contact bridge there.
inline constexpr double kWideRmin = 5.27e-6, kWideRmax = 52.7e-6, kWideSuction = 1e3;
inline const tables::BridgeTable& wide_table() {
  static const tables::BridgeTable t = [] {
    tables::TableSpec s;
    s.theta_deg = kTheta;
    s.rmin_m = kWideRmin;
    s.rmax_m = kWideRmax;
    s.suctions_pa = {kWideSuction};
    s.gamma_n_per_m = kGamma;
    s.rel_accuracy = 1e-4;
    auto b = tables::BridgeTable::build(s, 2);
    if (!b) throw std::runtime_error("wet test wide table: build failed");
    return *b;
  }();
  return t;
}
inline CapillaryParams wide_params(MeniscusMode mode) {
  return CapillaryParams{kWideSuction, kGamma, kTheta, mode, {std::shared_ptr<const tables::BridgeTable>{}, &wide_table()}};
}

}  // namespace pendular::capillary::test
