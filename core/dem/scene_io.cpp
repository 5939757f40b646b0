#include "dem/scene_io.h"

#include "dem/byte_io.h"

namespace pendular::dem {

namespace {

constexpr char kMagic[8] = {'P', 'N', 'D', 'L', 'S', 'C', 'N', 'E'};

void put(bytes::Writer& w, const Eigen::Matrix3d& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w.f64(m(r, c));
}
Eigen::Matrix3d get_matrix(bytes::Reader& r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) m(i, c) = r.f64();
  return m;
}
void put(bytes::Writer& w, const V3& v) {
  w.f64(v.x);
  w.f64(v.y);
  w.f64(v.z);
}
V3 get_v3(bytes::Reader& r) {
  V3 v;
  v.x = r.f64();
  v.y = r.f64();
  v.z = r.f64();
  return v;
}
void put(bytes::Writer& w, const std::vector<double>& v) {
  w.u64(v.size());
  for (double x : v) w.f64(x);
}
std::vector<double> get_doubles(bytes::Reader& r) {
  const std::size_t k = r.count(8);
  std::vector<double> v(k);
  for (auto& x : v) x = r.f64();
  return v;
}

// An enum stored as its index, refused beyond `count` values.
template <class E>
E get_enum(bytes::Reader& r, std::uint32_t count) {
  const std::uint32_t v = r.u32();
  if (v >= count) r.ok = false;
  return static_cast<E>(r.ok ? v : 0);
}

void put_settings(bytes::Writer& w, const SceneSettings& s) {
  w.u32(static_cast<std::uint32_t>(s.law));
  w.u32(static_cast<std::uint32_t>(s.rolling));
  const LawParams& p = s.params;
  for (double x : {p.young_pa, p.poisson_ratio, p.kn_n_per_m, p.stiffness_ratio, p.friction_coefficient,
                   p.gamma_n_per_s, p.gamma_t_per_s, p.rolling_friction, p.rolling_stiffness_ratio,
                   p.rolling_damping_ratio})
    w.f64(x);
  w.f64(s.local_damping);
  w.f64(s.timestep_s);
  w.f64(s.timestep_safety);
  const NeighborSettings& n = s.neighbor;
  w.f64(n.skin_m);
  w.f64(n.range_factor);
  w.flag(n.sort_particles);
  w.flag(n.menisci);
  w.flag(n.range_for_menisci_only);
  w.flag(n.reduced_mass);
  w.flag(n.rolling);
  w.u32(static_cast<std::uint32_t>(s.pair_kernel));
  w.u64(s.particles_per_chunk);
  w.flag(s.capillary.has_value());
  if (s.capillary) {
    w.f64(s.capillary->suction_pa);
    w.f64(s.capillary->gamma_n_per_m);
    w.f64(s.capillary->theta_deg);
    w.u32(static_cast<std::uint32_t>(s.capillary->mode));
  }
}

SceneSettings get_settings(bytes::Reader& r) {
  SceneSettings s;
  s.law = get_enum<ContactLaw>(r, kContactLawCount);
  s.rolling = get_enum<RollingModel>(r, kRollingModelCount);
  LawParams& p = s.params;
  for (double* x : {&p.young_pa, &p.poisson_ratio, &p.kn_n_per_m, &p.stiffness_ratio, &p.friction_coefficient,
                    &p.gamma_n_per_s, &p.gamma_t_per_s, &p.rolling_friction, &p.rolling_stiffness_ratio,
                    &p.rolling_damping_ratio})
    *x = r.f64();
  s.local_damping = r.f64();
  s.timestep_s = r.f64();
  s.timestep_safety = r.f64();
  NeighborSettings& n = s.neighbor;
  n.skin_m = r.f64();
  n.range_factor = r.f64();
  n.sort_particles = r.flag();
  n.menisci = r.flag();
  n.range_for_menisci_only = r.flag();
  n.reduced_mass = r.flag();
  n.rolling = r.flag();
  s.pair_kernel = get_enum<PairKernel>(r, 3);
  s.particles_per_chunk = static_cast<std::size_t>(r.u64());
  if (r.flag()) {
    capillary::CapillaryParams c;
    c.suction_pa = r.f64();
    c.gamma_n_per_m = r.f64();
    c.theta_deg = r.f64();
    c.mode = get_enum<capillary::MeniscusMode>(r, 4);
    s.capillary = c;
  }
  s.threads = 1;
  s.simd = Simd::automatic;
  return s;
}

}  // namespace

void write_scene_state(bytes::Writer& w, const SceneState& s) {
  put_settings(w, s.settings);
  put(w, s.cell_h);
  put(w, s.velocity_gradient);
  w.f64(s.timestep_s);
  w.f64(s.time_s);
  w.i64(s.steps);
  const Particles& p = s.particles;
  w.u64(p.id.size());
  for (std::uint32_t id : p.id) w.u32(id);
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                        &p.tz, &p.radius, &p.inv_mass, &p.inv_inertia})
    put(w, *v);
  const PairListState& l = s.pairs;
  w.u64(l.pairs.size());
  for (const Pair& q : l.pairs) {
    w.u32(q.i);
    w.u32(q.j);
    w.u32(q.image);
  }
  w.u64(l.state.size());
  for (const PairState& q : l.state) put(w, q.shear_force_n);
  w.u64(l.rolling.size());
  for (const RollingState& q : l.rolling) put(w, q.spring_n);
  w.u64(l.meniscus.size());
  for (const capillary::Meniscus& m : l.meniscus) {
    w.flag(m.present);
    w.f32(m.fstar);
  }
  w.u64(l.bridge.size());
  for (const BridgeCache& b : l.bridge) {
    w.f64(b.contact_force_n);
    w.f64(b.rupture_dstar);
  }
  put(w, l.ref_x);
  put(w, l.ref_y);
  put(w, l.ref_z);
  w.i64(l.rebuild_count);
  put(w, l.h_ref_inv);
  w.f64(l.max_cutoff_m);
  const StepMeasure& m = s.measure;
  for (const auto& t : m.stress.moment_nm) put(w, t);
  for (int k = 0; k < 3; ++k) w.f64(m.affine_stiffness_n_m[k]);
  w.i64(m.contacts);
  w.f64(m.contact_force_sum_n);
  w.f64(m.elastic_energy_j);
  w.f64(m.net_force_sum_n);
  w.i64(m.menisci);
}

bool read_scene_state(bytes::Reader& r, SceneState* out, std::string* why) {
  SceneState s;
  s.settings = get_settings(r);
  s.cell_h = get_matrix(r);
  s.velocity_gradient = get_matrix(r);
  s.timestep_s = r.f64();
  s.time_s = r.f64();
  s.steps = r.i64();
  Particles& p = s.particles;
  p.id.resize(r.count(4));
  for (auto& id : p.id) id = r.u32();
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty,
                  &p.tz, &p.radius, &p.inv_mass, &p.inv_inertia})
    *v = get_doubles(r);
  PairListState& l = s.pairs;
  l.pairs.resize(r.count(12));
  for (Pair& q : l.pairs) {
    q.i = r.u32();
    q.j = r.u32();
    q.image = r.u32();
  }
  l.state.resize(r.count(24));
  for (PairState& q : l.state) q.shear_force_n = get_v3(r);
  l.rolling.resize(r.count(24));
  for (RollingState& q : l.rolling) q.spring_n = get_v3(r);
  l.meniscus.resize(r.count(5));
  for (capillary::Meniscus& m : l.meniscus) {
    m.present = r.flag();
    m.fstar = r.f32();
  }
  l.bridge.resize(r.count(16));
  for (BridgeCache& b : l.bridge) {
    b.contact_force_n = r.f64();
    b.rupture_dstar = r.f64();
  }
  l.ref_x = get_doubles(r);
  l.ref_y = get_doubles(r);
  l.ref_z = get_doubles(r);
  l.rebuild_count = r.i64();
  l.h_ref_inv = get_matrix(r);
  l.max_cutoff_m = r.f64();
  StepMeasure& m = s.measure;
  for (auto& t : m.stress.moment_nm) t = get_matrix(r);
  for (int k = 0; k < 3; ++k) m.affine_stiffness_n_m[k] = r.f64();
  m.contacts = r.i64();
  m.contact_force_sum_n = r.f64();
  m.elastic_energy_j = r.f64();
  m.net_force_sum_n = r.f64();
  m.menisci = r.i64();
  if (!r.ok) {
    if (why) *why = "scene state truncated or malformed";
    return false;
  }
  if (const std::string bad = check_scene_state(s); !bad.empty()) {
    if (why) *why = "scene state inconsistent: " + bad;
    return false;
  }
  *out = std::move(s);
  return true;
}

std::vector<std::uint8_t> serialize_scene_state(const SceneState& s) {
  bytes::Writer w;
  w.raw(kMagic, 8);
  w.u32(kSceneStateFormat);
  write_scene_state(w, s);
  return w.finish();
}

std::optional<SceneState> deserialize_scene_state(const std::uint8_t* data, std::size_t size, std::string* error) {
  const auto fail = [&](const std::string& why) -> std::optional<SceneState> {
    if (error) *error = why;
    return std::nullopt;
  };
  bytes::Reader r;
  if (data == nullptr || size < 8 + 4 + 8 || std::memcmp(data, kMagic, 8) != 0) return fail("not a scene state");
  if (!bytes::checked_body(data, size, &r)) return fail("scene state damaged (checksum mismatch)");
  r.pos = 8;
  const std::uint32_t format = r.u32();
  if (format != kSceneStateFormat)
    return fail("scene state format " + std::to_string(format) + ", this build reads " +
                std::to_string(kSceneStateFormat));
  SceneState s;
  std::string why;
  if (!read_scene_state(r, &s, &why)) return fail(why);
  if (r.pos != r.n) return fail("scene state has trailing bytes");
  return s;
}

std::optional<SceneState> deserialize_scene_state(const std::vector<std::uint8_t>& blob, std::string* error) {
  return deserialize_scene_state(blob.data(), blob.size(), error);
}

}  // namespace pendular::dem
