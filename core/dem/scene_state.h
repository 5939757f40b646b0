// The whole state a scene's continuation depends on, as values: a scene made from it
// (Scene(SceneState)) steps on exactly as the scene it was taken from (Scene::state()) would, to
// the last bit. What a scene recomputes on demand (the chunk decomposition, the kinematics copy of
// the blocked kernel, the CSR view and hot-loop copies of the pair list) is not part of it, because
// rebuilding them gives the same values.
//
// Serialized by dem/scene_io.h (versioned, checksummed bytes).
#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "dem/pair_list.h"
#include "dem/particles.h"
#include "dem/scene.h"

namespace pendular::dem {

struct SceneState {
  // Every per-particle array: positions (as the last list build left them, wrapped or not),
  // fluctuating velocities, spins, the last step's forces and torques, radii, 1/m, 1/I, ids.
  Particles particles;
  Eigen::Matrix3d cell_h = Eigen::Matrix3d::Identity();              // cell matrix, m
  Eigen::Matrix3d velocity_gradient = Eigen::Matrix3d::Zero();      // L, 1/s
  // The scene's settings as it holds them (skin resolved, range factor raised, list flags set).
  // `threads` and `simd` are the restorer's choice (results do not depend on them). `capillary`
  // keeps suction, gamma, theta and mode; its table is the restorer's to supply (a serialized state
  // carries none), and Scene(SceneState) validates it as set_capillary does.
  SceneSettings settings;
  double timestep_s = 0.0;
  double time_s = 0.0;
  std::int64_t steps = 0;
  PairListState pairs;  // pairs, springs, menisci, rolling springs, lookup caches, build reference
  StepMeasure measure;  // the last measuring step's sums (a servo reads them)
};

// The first inconsistency of a state (array sizes, indices, orders, values a scene cannot hold:
// non-finite numbers, radii or masses <= 0, a degenerate cell), or an empty string. Scene(SceneState)
// and the deserializer call it, so a damaged state is refused, never stepped.
std::string check_scene_state(const SceneState& s);

}  // namespace pendular::dem
