// Material and sample parameters shared by all protocols, with the paper's defaults (Table 1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/psd.h"
#include "dem/scene.h"

namespace pendular::experiments {

struct MaterialSpec {
  double young_pa = 50e6;           // Y
  double stiffness_ratio = 0.5;     // P = ks / kn
  double friction_deg = 30.0;       // contact friction angle phi (loading)
  double density_kg_m3 = 2650.0;
  double local_damping = 0.2;       // Cundall
  double timestep_safety = 0.5;     // fraction of the critical (P-wave) step
};

struct SampleSpec {
  std::size_t particles = 2000;
  std::uint64_t seed = 1;
  // Size distribution: empty = Table 1 (D50 = 0.058 mm, Dmax/Dmin = 3, linear by mass).
  std::vector<dem::PsdPoint> psd_curve;
  double cloud_solid_fraction = 0.25;  // of the random loose cloud before compaction
};

// Unused for now: the slot where a wet capillary law (a second pairwise law with a longer range,
// about 0.4 R beyond contact) will be configured. Protocols reject enabled = true until it exists.
struct FluidSpec {
  bool enabled = false;
  double suction_pa = 0.0;
  double contact_angle_deg = 0.0;
  double surface_tension_n_per_m = 0.073;
  double range_factor = 0.4;  // interaction reach beyond contact / larger radius
};

dem::ParticleSizeDistribution make_psd(const SampleSpec& s);
double median_diameter_m(const SampleSpec& s);
// Scene settings for the paper's law with the given contact friction.
dem::SceneSettings paper_scene_settings(const MaterialSpec& m, double friction_deg, int threads);
// Throws std::invalid_argument naming the field if a parameter is out of range.
void validate(const MaterialSpec& m);
void validate(const SampleSpec& s);
void validate(const FluidSpec& f);

}  // namespace pendular::experiments
