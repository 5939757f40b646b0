// The dry prepared sample of a triaxial test, as bytes a cache keeps (experiments/sample_cache.h).
//
// A dry triaxial and a wet one with menisci formed before loading (Wetting::before_loading) both
// start from the same state: the loose cloud compacted to sigma3 at the preparation friction, then
// re-balanced at the loading friction ("stabilisation"). Nothing of the liquid enters it, so every
// job of a campaign that differs only in theta, suction or loading settings shares one. Wet
// compaction (Wetting::during_compaction) depends on the liquid and is not shared.
//
// The key is the FNV-1a 64 of a canonical encoding of what determines that state (below); the blob
// carries the encoding itself, so a key collision is a miss, never another sample's start.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/scene_state.h"
#include "experiments/triaxial.h"

namespace pendular::experiments {

// Bump whenever the preparation's code changes what it produces for the same spec (the loose cloud,
// the compaction servo, the stabilisation, the engine's step, the defaults of paper_scene_settings):
// samples stored under the old value are then never found. The serialized scene's own format
// (dem::kSceneStateFormat) is part of the key too.
inline constexpr std::uint32_t kPreparationVersion = 2;  // 2: the rolling torques summed per pair (docs/dem.md)

struct PreparedSampleKey {
  // The canonical bytes: preparation version and scene-state format, the sample (count, seed, size
  // distribution, cloud fraction, chunking; a given packing's every value), the material (contact
  // law, stiffness, Poisson, loading friction, density, damping, time-step safety, rolling), the
  // preset's resolved compaction friction, sigma3, tolerance, unbalanced threshold, inertial cap,
  // step limit and check interval. Not in it, because the state does not depend on them: threads,
  // SIMD lanes, the liquid, and everything about loading.
  std::vector<std::uint8_t> canonical;
  std::string hex;  // 16 lower-case hex digits of FNV-1a 64 over `canonical`: the cache's key
};

// The key of the spec's dry prepared sample; nullopt when its preparation is not shared (a wet
// compaction).
std::optional<PreparedSampleKey> prepared_sample_key(const TriaxialSpec& spec);

// The state after stabilisation and what the protocol measured on the way there (the run's
// summary reports them, so a run from the cache reports the same).
struct PreparedSample {
  dem::SceneState scene;
  bool converged = false;  // of the compaction
  double porosity = 0.0, p_pa = 0.0, coordination = 0.0, unbalanced = 0.0;
  Eigen::Matrix3d stress_pa = Eigen::Matrix3d::Zero();
  double timestep_s = 0.0, critical_timestep_s = 0.0;
  std::int64_t preparation_steps = 0;
  std::int64_t stabilisation_steps = 0;
};

// "PNDLPREP" | u32 format | canonical key | measurements | scene state | u64 FNV-1a checksum.
std::vector<std::uint8_t> encode_prepared_sample(const PreparedSample& s, const PreparedSampleKey& key);
// nullopt, with `why`, for bytes that are damaged (checksum), truncated, of another format, of
// another key's sample, or whose scene no scene can hold.
std::optional<PreparedSample> decode_prepared_sample(const std::vector<std::uint8_t>& bytes,
                                                     const PreparedSampleKey& key, std::string* why);

}  // namespace pendular::experiments
