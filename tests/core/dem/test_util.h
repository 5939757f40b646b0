// Small builders for hand-made scenes.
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

}  // namespace pendular::dem::testing
