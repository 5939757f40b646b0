// Small builders for hand-made scenes.
#pragma once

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

}  // namespace pendular::dem::testing
