// A scene's state as values and as bytes (dem/scene_state.h, dem/scene_io.h): a scene restored from
// its serialized state steps on bit for bit as the original does, and a damaged or inconsistent
// byte string is refused, never stepped.
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dem/byte_io.h"
#include "dem/loose_cloud.h"
#include "dem/scene.h"
#include "dem/scene_io.h"
#include "dem/scene_state.h"

namespace pendular::dem {
namespace {

struct Variant {
  ContactLaw law = ContactLaw::linear;
  double rolling_friction = 0.0;
  std::size_t particles_per_chunk = kParticlesPerChunk;
};

Scene compressing_cloud(const Variant& v, int threads) {
  CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.35;
  spec.seed = 7;
  Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  SceneSettings set;
  set.threads = threads;
  set.law = v.law;
  set.particles_per_chunk = v.particles_per_chunk;
  if (v.rolling_friction > 0) {
    set.rolling = RollingModel::sds;
    set.params.rolling_friction = v.rolling_friction;
  }
  Scene s(std::move(pk.particles), pk.cell, set);
  s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_scene(const Scene& a, const Scene& b) {
  const Particles &p = a.particles(), &q = b.particles();
  ASSERT_EQ(p.id, q.id);
  EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.z, q.z));
  EXPECT_TRUE(same_bits(p.vx, q.vx) && same_bits(p.vy, q.vy) && same_bits(p.vz, q.vz));
  EXPECT_TRUE(same_bits(p.wx, q.wx) && same_bits(p.wy, q.wy) && same_bits(p.wz, q.wz));
  EXPECT_TRUE(same_bits(p.fx, q.fx) && same_bits(p.fy, q.fy) && same_bits(p.fz, q.fz));
  EXPECT_TRUE(same_bits(p.tx, q.tx) && same_bits(p.ty, q.ty) && same_bits(p.tz, q.tz));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(a.cell().h()(r, c), b.cell().h()(r, c)));
  EXPECT_TRUE(same_bits(a.time_s(), b.time_s()));
  EXPECT_EQ(a.steps_done(), b.steps_done());
  EXPECT_EQ(a.pair_list().rebuild_count, b.pair_list().rebuild_count);
  ASSERT_EQ(a.pair_list().pairs.size(), b.pair_list().pairs.size());
  for (std::size_t k = 0; k < a.pair_list().pairs.size(); ++k) {
    const V3 &s = a.pair_list().state[k].shear_force_n, &t = b.pair_list().state[k].shear_force_n;
    ASSERT_TRUE(same_bits(s.x, t.x) && same_bits(s.y, t.y) && same_bits(s.z, t.z)) << "pair " << k;
  }
  const StepMeasure &m = a.last_measure(), &n = b.last_measure();
  EXPECT_EQ(m.contacts, n.contacts);
  EXPECT_TRUE(same_bits(m.elastic_energy_j, n.elastic_energy_j));
  EXPECT_TRUE(same_bits(m.net_force_sum_n, n.net_force_sum_n));
  for (std::size_t t = 0; t < m.stress.moment_nm.size(); ++t)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(same_bits(m.stress.moment_nm[t](r, c), n.stress.moment_nm[t](r, c)));
}

// Steps `a` and `b` side by side, measuring every 50th step, and compares them after each measure.
void step_both(Scene& a, Scene& b, int steps) {
  for (int k = 0; k < steps; ++k) {
    const bool measure = k % 50 == 49;
    a.step(measure);
    b.step(measure);
    if (measure) {
      expect_same_scene(a, b);
      if (::testing::Test::HasFailure()) FAIL() << "diverged at step " << a.steps_done();
    }
  }
}

class RestoredScene : public ::testing::TestWithParam<Variant> {};

TEST_P(RestoredScene, StepsOnBitIdenticallyToTheOriginal) {
  Scene a = compressing_cloud(GetParam(), 1);
  a.run(1200);  // a compacting cloud: contacts, springs and several rebuilds behind it
  ASSERT_GT(a.pair_list().rebuild_count, 2);
  const std::vector<std::uint8_t> blob = serialize_scene_state(a.state());
  std::string error;
  std::optional<SceneState> st = deserialize_scene_state(blob, &error);
  ASSERT_TRUE(st) << error;
  st->settings.threads = 2;  // the restorer's choice: results do not depend on it
  Scene b(std::move(*st));
  expect_same_scene(a, b);
  const std::int64_t rebuilds = a.pair_list().rebuild_count;
  step_both(a, b, 1500);
  EXPECT_GT(a.pair_list().rebuild_count, rebuilds) << "the continuation should cross a list rebuild";
  // And the restored scene's own state serializes to the same bytes as the original's.
  EXPECT_EQ(serialize_scene_state(a.state()), serialize_scene_state(b.state()));
}

INSTANTIATE_TEST_SUITE_P(Laws, RestoredScene,
                         ::testing::Values(Variant{ContactLaw::linear, 0.0, kParticlesPerChunk},
                                           Variant{ContactLaw::linear, 0.0, 64},  // several chunks
                                           Variant{ContactLaw::hertz_mindlin, 0.1, kParticlesPerChunk}),
                         [](const ::testing::TestParamInfo<Variant>& p) { return "case" + std::to_string(p.index); });

TEST(SceneState, EveryDamagedByteIsRefused) {
  Scene a = compressing_cloud(Variant{}, 1);
  a.run(300);
  const std::vector<std::uint8_t> blob = serialize_scene_state(a.state());
  ASSERT_TRUE(deserialize_scene_state(blob));
  // One flipped bit anywhere (magic, format, body or checksum).
  for (std::size_t k = 0; k < blob.size(); k += 1 + blob.size() / 997) {
    std::vector<std::uint8_t> bad = blob;
    bad[k] ^= 0x10;
    std::string error;
    EXPECT_FALSE(deserialize_scene_state(bad, &error)) << "byte " << k;
    EXPECT_FALSE(error.empty());
  }
  // Truncated, extended, empty.
  for (std::size_t len : {std::size_t{0}, std::size_t{7}, std::size_t{20}, blob.size() / 2, blob.size() - 1}) {
    std::vector<std::uint8_t> cut(blob.begin(), blob.begin() + static_cast<std::ptrdiff_t>(len));
    EXPECT_FALSE(deserialize_scene_state(cut)) << "length " << len;
  }
  std::vector<std::uint8_t> longer = blob;
  longer.push_back(0);
  EXPECT_FALSE(deserialize_scene_state(longer));
  EXPECT_FALSE(deserialize_scene_state(nullptr, 0));
}

// A blob whose checksum is right but whose format number is another: refused with the numbers.
TEST(SceneState, AnotherFormatIsRefused) {
  Scene a = compressing_cloud(Variant{}, 1);
  std::vector<std::uint8_t> blob = serialize_scene_state(a.state());
  blob[8] = static_cast<std::uint8_t>(kSceneStateFormat + 1);
  blob.resize(blob.size() - 8);
  const std::uint64_t sum = bytes::fnv1a64(blob.data(), blob.size());
  for (int i = 0; i < 8; ++i) blob.push_back(static_cast<std::uint8_t>(sum >> (8 * i)));
  std::string error;
  EXPECT_FALSE(deserialize_scene_state(blob, &error));
  EXPECT_NE(error.find("format"), std::string::npos) << error;
}

// A well-formed blob of a state no scene can hold (its checksum is right): refused by the
// deserializer, and by the scene constructor when handed directly.
TEST(SceneState, AnInconsistentStateIsRefused) {
  Scene a = compressing_cloud(Variant{}, 1);
  a.run(100);
  const SceneState good = a.state();
  std::vector<SceneState> bad(5, good);
  bad[0].particles.radius[3] = -1e-5;
  bad[1].particles.vx[2] = std::numeric_limits<double>::quiet_NaN();
  bad[2].pairs.pairs.back().j = static_cast<std::uint32_t>(good.particles.size());
  bad[3].pairs.state.pop_back();
  bad[4].cell_h(2, 2) = 0.0;
  for (std::size_t k = 0; k < bad.size(); ++k) {
    EXPECT_FALSE(check_scene_state(bad[k]).empty()) << "case " << k;
    std::string error;
    EXPECT_FALSE(deserialize_scene_state(serialize_scene_state(bad[k]), &error)) << "case " << k;
    EXPECT_NE(error.find("inconsistent"), std::string::npos) << error;
    EXPECT_THROW(Scene{bad[k]}, std::invalid_argument) << "case " << k;
  }
  EXPECT_TRUE(check_scene_state(good).empty());
}

}  // namespace
}  // namespace pendular::dem
