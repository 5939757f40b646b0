#include "experiments/prepared_sample.h"

#include <cstdio>

#include "dem/byte_io.h"
#include "dem/scene_io.h"

namespace pendular::experiments {

namespace {

constexpr char kMagic[8] = {'P', 'N', 'D', 'L', 'P', 'R', 'E', 'P'};
// The blob's layout (not the preparation's: that is kPreparationVersion, inside the key).
// 2: the embedded scene state's format 2 (dem/scene_io.h).
constexpr std::uint32_t kPreparedSampleFormat = 2;

void put(dem::bytes::Writer& w, const Eigen::Matrix3d& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w.f64(m(r, c));
}

void put(dem::bytes::Writer& w, const std::vector<double>& v) {
  w.u64(v.size());
  for (double x : v) w.f64(x);
}

// Every value of a given packing: its positions, radii and masses determine the compaction.
void put_packing(dem::bytes::Writer& w, const dem::Packing& pk) {
  put(w, pk.cell.h());
  put(w, pk.cell.velocity_gradient());
  const dem::Particles& p = pk.particles;
  w.u64(p.id.size());
  for (std::uint32_t id : p.id) w.u32(id);
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.radius, &p.inv_mass,
                        &p.inv_inertia})
    put(w, *v);
}

void put_sample(dem::bytes::Writer& w, const SampleSpec& s) {
  w.u64(s.particles);
  w.u64(s.seed);
  w.u64(s.psd_curve.size());
  for (const dem::PsdPoint& q : s.psd_curve) {
    w.f64(q.diameter_m);
    w.f64(q.mass_fraction_passing);
  }
  w.f64(s.cloud_solid_fraction);
  w.u64(s.particles_per_chunk);
  w.flag(s.packing != nullptr);
  if (s.packing) put_packing(w, *s.packing);
  w.flag(s.as_prepared);
}

void put_material(dem::bytes::Writer& w, const MaterialSpec& m) {
  w.u32(static_cast<std::uint32_t>(m.contact_law));
  for (double x : {m.young_pa, m.stiffness_ratio, m.friction_deg, m.density_kg_m3, m.local_damping, m.timestep_safety,
                   m.poisson_ratio, m.rolling_friction, m.rolling_stiffness_ratio, m.rolling_damping_ratio})
    w.f64(x);
}

std::string hex16(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void put_measurements(dem::bytes::Writer& w, const PreparedSample& s) {
  w.flag(s.converged);
  for (double x : {s.porosity, s.p_pa, s.coordination, s.unbalanced, s.timestep_s, s.critical_timestep_s}) w.f64(x);
  put(w, s.stress_pa);
  w.i64(s.preparation_steps);
  w.i64(s.stabilisation_steps);
}

void get_measurements(dem::bytes::Reader& r, PreparedSample* s) {
  s->converged = r.flag();
  for (double* x : {&s->porosity, &s->p_pa, &s->coordination, &s->unbalanced, &s->timestep_s, &s->critical_timestep_s})
    *x = r.f64();
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) s->stress_pa(i, c) = r.f64();
  s->preparation_steps = r.i64();
  s->stabilisation_steps = r.i64();
}

}  // namespace

std::optional<PreparedSampleKey> prepared_sample_key(const TriaxialSpec& spec) {
  const IsotropicSpec prep = preparation_spec(spec);
  if (prep.fluid.enabled) return std::nullopt;
  dem::bytes::Writer w;
  w.u32(kPreparationVersion);
  w.u32(dem::kSceneStateFormat);
  put_sample(w, prep.sample);
  put_material(w, prep.material);
  // The preset matters only through the friction it resolves to: presets of one friction share.
  w.f64(preparation_friction_deg(prep));
  for (double x : {prep.pressure_pa, prep.stress_tolerance, prep.unbalanced_threshold, prep.max_inertial_number})
    w.f64(x);
  w.i64(prep.max_steps);
  w.i64(prep.check_interval);
  PreparedSampleKey key;
  key.canonical = std::move(w.b);
  key.hex = hex16(dem::bytes::fnv1a64(key.canonical.data(), key.canonical.size()));
  return key;
}

std::vector<std::uint8_t> encode_prepared_sample(const PreparedSample& s, const PreparedSampleKey& key) {
  dem::bytes::Writer w;
  for (char c : kMagic) w.u8(static_cast<std::uint8_t>(c));  // (w.raw on an empty vector trips a g++ 12 false warning)
  w.u32(kPreparedSampleFormat);
  w.u64(key.canonical.size());
  w.b.insert(w.b.end(), key.canonical.begin(), key.canonical.end());
  put_measurements(w, s);
  dem::write_scene_state(w, s.scene);
  return w.finish();
}

std::optional<PreparedSample> decode_prepared_sample(const std::vector<std::uint8_t>& bytes,
                                                     const PreparedSampleKey& key, std::string* why) {
  const auto fail = [&](const std::string& what) -> std::optional<PreparedSample> {
    if (why) *why = what;
    return std::nullopt;
  };
  dem::bytes::Reader r;
  if (bytes.size() < 8 + 4 + 8 || std::memcmp(bytes.data(), kMagic, 8) != 0) return fail("not a prepared sample");
  if (!dem::bytes::checked_body(bytes.data(), bytes.size(), &r)) return fail("damaged (checksum mismatch)");
  r.pos = 8;
  if (const std::uint32_t f = r.u32(); f != kPreparedSampleFormat)
    return fail("format " + std::to_string(f) + ", this build reads " + std::to_string(kPreparedSampleFormat));
  const std::size_t n = r.count(1);
  if (!r.ok || n != key.canonical.size() || std::memcmp(bytes.data() + r.pos, key.canonical.data(), n) != 0)
    return fail("it was prepared for another spec (same key hash)");
  r.pos += n;
  PreparedSample s;
  get_measurements(r, &s);
  std::string bad;
  if (!dem::read_scene_state(r, &s.scene, &bad)) return fail(bad);
  if (!r.ok || r.pos != r.n) return fail("truncated or trailing bytes");
  return s;
}

}  // namespace pendular::experiments
