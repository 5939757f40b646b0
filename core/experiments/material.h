// Material and sample parameters shared by all protocols, with the paper's defaults (Table 1).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/packing_io.h"
#include "dem/psd.h"
#include "dem/scene.h"
#include "tables/bridge_table.h"
#include "capillary/meniscus_mode.h"

namespace pendular::experiments {

struct MaterialSpec {
  double young_pa = 50e6;           // Y
  double stiffness_ratio = 0.5;     // P = ks / kn
  double friction_deg = 30.0;       // contact friction angle phi (loading)
  double density_kg_m3 = 2650.0;
  double local_damping = 0.2;       // Cundall
  double timestep_safety = 0.5;     // fraction of the critical step (the normal model's: dem/law/)
  // The contact law (dem/law/law_list.h): the paper's linear one, or Hertz-Mindlin with
  // young_pa as the spheres' E and this Poisson ratio (stiffness_ratio then unused).
  dem::ContactLaw contact_law = dem::ContactLaw::linear;
  double poisson_ratio = 0.25;
  // Rolling resistance (dem/law/rolling.h): off at 0; else the rolling moment is capped at
  // rolling_friction R* fn, with a spring rolling_stiffness_ratio kn and a dashpot
  // rolling_damping_ratio of its critical damping.
  double rolling_friction = 0.0;
  double rolling_stiffness_ratio = 0.5;
  double rolling_damping_ratio = 0.3;
};

struct SampleSpec {
  std::size_t particles = 2000;
  std::uint64_t seed = 1;
  // Size distribution: empty = Table 1 (D50 = 0.058 mm, Dmax/Dmin = 3, linear by mass).
  std::vector<dem::PsdPoint> psd_curve;
  double cloud_solid_fraction = 0.25;  // of the random loose cloud before compaction
  // Engine settings of the sample's scene. The step's fixed decomposition
  // (dem::SceneSettings::particles_per_chunk) is part of what determines a run's bits, unlike the
  // thread count; tests lower it to cut small samples into several chunks. The SIMD lanes give the
  // same bits whatever they are (tests run each).
  std::size_t particles_per_chunk = dem::kParticlesPerChunk;
  dem::Simd simd = dem::Simd::automatic;
  // A given packing instead of the loose cloud (pendular-run --packing, a spec's scene.packing):
  // the protocol compacts from it (or, as_prepared, starts from it as it is). Its own radii make
  // the scene's bridge table; seed, psd_curve and cloud_solid_fraction are not used, and
  // `particles` must equal its count. Checked by check(SampleSpec) (validate.h).
  std::shared_ptr<const dem::Packing> packing;
  // With a packing: no compaction. The packing must already be at the protocol's stress (checked
  // at rest with the material's contact law: mean within preparation.stress_tolerance, each axis
  // within 5 times it) and dry.
  bool as_prepared = false;
};

// Deepest overlap a given packing may hold, as a fraction of the smaller radius of the pair: deep
// enough for packings compacted with a softer law (the peer-bench packings, made with a constant
// kn of 1450 N/m, pass it), shallow enough to refuse duplicates and spheres inside spheres.
inline constexpr double kMaxPackingOverlap = 0.25;

// Supplies the bridge table for a spec that tables::validate accepted (a daemon passes one backed by
// its table cache). Must return a non-null table built for exactly that spec, or throw
// std::runtime_error naming the cause. The protocol keeps the returned pointer while its scene lives.
using TableProvider = std::function<std::shared_ptr<const tables::BridgeTable>(const tables::TableSpec&)>;

// The wet capillary law (core/wet, pendular regime). Enabled: the protocol builds a scene bridge
// table for this fluid over the sample's radii (tables::BridgeTable::build, theta, suction, gamma,
// relative accuracy 1e-4) and passes it to the scene (dem::SceneSettings::capillary); the
// neighbour range follows from the table (capillary::interaction_range_factor). Servos use the total
// (contact + capillary) stress.
struct FluidSpec {
  bool enabled = false;
  double suction_pa = 0.0;
  double contact_angle_deg = 0.0;
  double surface_tension_n_per_m = 0.073;
  double range_factor = 0.4;  // unused: the scene derives the range from the bridge table
  capillary::MeniscusMode menisci = capillary::kDefaultMeniscusMode;
  // Relative accuracy target of the scene table (F*, V*; tables::TableSpec::rel_accuracy). The
  // default comes from the macroscale speed-against-error study in docs/wet.md.
  double table_accuracy = 1e-4;
  // Where the scene table comes from; empty = tables::BridgeTable::build in the calling thread(s).
  TableProvider table_provider;
};

dem::ParticleSizeDistribution make_psd(const SampleSpec& s);
// d50 by mass: of the size distribution, or of the given packing.
double median_diameter_m(const SampleSpec& s);
// Smallest and largest radius the sample can hold (the size distribution's bounds, or the
// packing's radii), m: what the scene's bridge table must cover.
std::pair<double, double> sample_radius_range_m(const SampleSpec& s);
// The starting packing of a preparation: the random loose cloud, or a copy of the given packing
// with masses from the material's density.
dem::Packing starting_packing(const SampleSpec& s, const MaterialSpec& m);
// Scene settings for the paper's law with the given contact friction (and the sample's engine
// settings).
dem::SceneSettings paper_scene_settings(const MaterialSpec& m, double friction_deg, int threads);
dem::SceneSettings paper_scene_settings(const MaterialSpec& m, const SampleSpec& sample, double friction_deg,
                                        int threads);
// Throws std::invalid_argument naming the field if a parameter is out of range.
void validate(const MaterialSpec& m);
void validate(const SampleSpec& s);
void validate(const FluidSpec& f);

// Scene bridge table for an enabled fluid over radii [rmin_m, rmax_m] (built with `threads`).
// Throws std::invalid_argument (fluid disabled or invalid, bad radii, a build without core/wet) or
// std::runtime_error (the table build failed), naming the cause.
std::shared_ptr<const tables::BridgeTable> build_fluid_table(const FluidSpec& f, double rmin_m, double rmax_m,
                                                             int threads);
// The same for a suction path: one scene table covering every suction of `suctions_pa` (sorted and
// de-duplicated here; f.suction_pa is not used). Uses f.table_provider when set.
std::shared_ptr<const tables::BridgeTable> build_fluid_table(const FluidSpec& f, const std::vector<double>& suctions_pa,
                                                             double rmin_m, double rmax_m, int threads);
// The table spec build_fluid_table asks for (theta, radii, sorted unique suctions, gamma, 1e-4).
tables::TableSpec fluid_table_spec(const FluidSpec& f, const std::vector<double>& suctions_pa, double rmin_m,
                                   double rmax_m);
// The scene's capillary block for an enabled fluid and its table (the table must outlive the scene).
capillary::CapillaryParams capillary_params(const FluidSpec& f, std::shared_ptr<const tables::BridgeTable> table);

}  // namespace pendular::experiments
