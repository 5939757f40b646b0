#include "experiments/material.h"
#include "experiments/validate.h"

#include "dem/loose_cloud.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace pendular::experiments {

dem::ParticleSizeDistribution make_psd(const SampleSpec& s) {
  if (s.psd_curve.empty()) return dem::ParticleSizeDistribution::paper_default();
  return dem::ParticleSizeDistribution(s.psd_curve);
}

double median_diameter_m(const SampleSpec& s) {
  if (s.packing) return dem::median_diameter_m(s.packing->particles);
  return make_psd(s).diameter_at_mass_fraction(0.5);
}

std::pair<double, double> sample_radius_range_m(const SampleSpec& s) {
  if (s.packing && s.packing->particles.size() > 0) {
    const auto [lo, hi] = std::minmax_element(s.packing->particles.radius.begin(), s.packing->particles.radius.end());
    return {*lo, *hi};
  }
  const dem::ParticleSizeDistribution psd = make_psd(s);
  return {0.5 * psd.min_diameter_m(), 0.5 * psd.max_diameter_m()};
}

dem::Packing starting_packing(const SampleSpec& s, const MaterialSpec& m) {
  if (s.packing) {
    dem::Packing p = *s.packing;
    dem::Particles fresh;
    const dem::Particles& g = s.packing->particles;
    for (std::size_t i = 0; i < g.size(); ++i) fresh.add(g.x[i], g.y[i], g.z[i], g.radius[i], m.density_kg_m3);
    p.particles = std::move(fresh);
    return p;
  }
  dem::CloudSpec cloud;
  cloud.particles = s.particles;
  cloud.solid_fraction = s.cloud_solid_fraction;
  cloud.density_kg_m3 = m.density_kg_m3;
  cloud.seed = s.seed;
  return dem::make_loose_cloud(cloud, make_psd(s));
}

dem::SceneSettings paper_scene_settings(const MaterialSpec& m, double friction_deg, int threads) {
  dem::SceneSettings set;
  set.law = m.contact_law;
  set.rolling = m.rolling_friction > 0 ? dem::RollingModel::sds : dem::RollingModel::none;
  set.params.young_pa = m.young_pa;
  set.params.stiffness_ratio = m.stiffness_ratio;
  set.params.poisson_ratio = m.poisson_ratio;
  set.params.rolling_friction = m.rolling_friction;
  set.params.rolling_stiffness_ratio = m.rolling_stiffness_ratio;
  set.params.rolling_damping_ratio = m.rolling_damping_ratio;
  set.params.friction_coefficient = std::tan(friction_deg * std::numbers::pi / 180.0);
  set.local_damping = m.local_damping;
  set.timestep_safety = m.timestep_safety;
  set.threads = threads;
  return set;
}

dem::SceneSettings paper_scene_settings(const MaterialSpec& m, const SampleSpec& sample, double friction_deg,
                                        int threads) {
  dem::SceneSettings set = paper_scene_settings(m, friction_deg, threads);
  set.particles_per_chunk = sample.particles_per_chunk;
  set.simd = sample.simd;
  return set;
}

namespace {
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

void validate(const MaterialSpec& m) {
  if (auto e = check(m)) throw_field_error(*e);
}

void validate(const SampleSpec& s) {
  if (auto e = check(s)) throw_field_error(*e);
}

void validate(const FluidSpec& f) {
  if (auto e = check(f)) throw_field_error(*e);
}

tables::TableSpec fluid_table_spec(const FluidSpec& f, const std::vector<double>& suctions_pa, double rmin_m,
                                   double rmax_m) {
  tables::TableSpec ts;
  ts.theta_deg = f.contact_angle_deg;
  ts.rmin_m = rmin_m;
  ts.rmax_m = rmax_m;
  ts.suctions_pa = suctions_pa;
  std::sort(ts.suctions_pa.begin(), ts.suctions_pa.end());
  ts.suctions_pa.erase(std::unique(ts.suctions_pa.begin(), ts.suctions_pa.end()), ts.suctions_pa.end());
  ts.gamma_n_per_m = f.surface_tension_n_per_m;
  ts.rel_accuracy = f.table_accuracy;
  return ts;
}

std::shared_ptr<const tables::BridgeTable> build_fluid_table(const FluidSpec& f, double rmin_m, double rmax_m,
                                                             int threads) {
  return build_fluid_table(f, std::vector<double>{f.suction_pa}, rmin_m, rmax_m, threads);
}

std::shared_ptr<const tables::BridgeTable> build_fluid_table(const FluidSpec& f, const std::vector<double>& suctions_pa,
                                                             double rmin_m, double rmax_m, int threads) {
  require(f.enabled, "build_fluid_table: the fluid is not enabled");
  require(!suctions_pa.empty(), "build_fluid_table: suctions_pa must hold at least one suction");
  FluidSpec checked = f;  // f.suction_pa is not used here: check the other fields with the path's first
  checked.suction_pa = suctions_pa.front();
  validate(checked);
  require(rmin_m > 0 && rmin_m <= rmax_m, "build_fluid_table: radii must satisfy 0 < rmin <= rmax");
#if !PENDULAR_EXPERIMENTS_WET
  (void)threads;
  throw std::invalid_argument("fluid.enabled: this build has no core/wet (PENDULAR_CORE_PARTS)");
#else
  const tables::TableSpec ts = fluid_table_spec(f, suctions_pa, rmin_m, rmax_m);
  if (const auto e = tables::validate(ts))
    throw std::invalid_argument("fluid: bridge table spec: " + e->field + ": " + e->message);
  if (f.table_provider) {
    std::shared_ptr<const tables::BridgeTable> t = f.table_provider(ts);
    if (!t || t->empty()) throw std::runtime_error("fluid: the table provider returned no table");
    return t;
  }
  tables::InputError err;
  std::optional<tables::BridgeTable> t = tables::BridgeTable::build(ts, std::max(1, threads), {}, &err);
  if (!t) {
    if (!err.field.empty()) throw std::invalid_argument("fluid: bridge table spec: " + err.field + ": " + err.message);
    throw std::runtime_error("fluid: bridge table build failed: " + err.message);
  }
  return std::make_shared<const tables::BridgeTable>(std::move(*t));
#endif
}

capillary::CapillaryParams capillary_params(const FluidSpec& f, std::shared_ptr<const tables::BridgeTable> table) {
  return capillary::CapillaryParams{f.suction_pa, f.surface_tension_n_per_m, f.contact_angle_deg, f.menisci,
                                    std::move(table)};
}

}  // namespace pendular::experiments
