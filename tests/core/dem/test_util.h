// Small builders for hand-made scenes, and comparisons of two scenes' measuring sums.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "dem/scene.h"

namespace pendular::dem::testing {

inline SceneSettings undamped_paper_settings() {
  SceneSettings s;
  s.law = ContactLaw::linear;
  s.local_damping = 0.0;
  s.neighbor.skin_m = 2e-6;
  s.neighbor.sort_particles = false;
  return s;
}

// Every sum of two measuring steps, bit for bit (EXPECT_EQ on doubles: no tolerance). what: which
// step, for the failure message.
inline void expect_same_measure(const StepMeasure& a, const StepMeasure& b, const std::string& what) {
  for (const ForceType t : {ForceType::kContact, ForceType::kCapillary})
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(a.stress.moment_nm[static_cast<std::size_t>(t)](r, c),
                  b.stress.moment_nm[static_cast<std::size_t>(t)](r, c))
            << what << ", force type " << static_cast<int>(t) << ", (" << r << ", " << c << ")";
  for (int c = 0; c < 3; ++c) EXPECT_EQ(a.affine_stiffness_n_m[c], b.affine_stiffness_n_m[c]) << what;
  EXPECT_EQ(a.contacts, b.contacts) << what;
  EXPECT_EQ(a.contact_force_sum_n, b.contact_force_sum_n) << what;
  EXPECT_EQ(a.elastic_energy_j, b.elastic_energy_j) << what;
  EXPECT_EQ(a.net_force_sum_n, b.net_force_sum_n) << what;
  EXPECT_EQ(a.menisci, b.menisci) << what;
}

// Steps a (measuring one step in `every`) and b (measuring every step) side by side; at each of a's
// measuring steps where useful(b's sums) holds, expects a's sums to be b's bit for bit. Returns how
// many steps it compared (it stops at the first that differs).
template <class Useful>
int step_comparing_measures(Scene& a, Scene& b, int steps, int every, Useful useful) {
  int compared = 0;
  for (int k = 0; k < steps; ++k) {
    const bool measure = k % every == every / 2;
    a.step(measure);
    b.step(true);
    if (measure && useful(b.last_measure())) {
      expect_same_measure(a.last_measure(), b.last_measure(), "step " + std::to_string(k));
      ++compared;
      if (::testing::Test::HasFailure()) break;
    }
  }
  return compared;
}

}  // namespace pendular::dem::testing
