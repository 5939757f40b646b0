// A wet scene's state (menisci, lookup caches, the capillary block) survives serialization: the
// restored scene, given its table again, steps on bit for bit as the original.
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dem/loose_cloud.h"
#include "dem/psd.h"
#include "dem/scene.h"
#include "dem/scene_io.h"
#include "dem/scene_state.h"
#include "tables/bridge_table.h"
#include "capillary/capillary_params.h"

namespace pendular::dem {
namespace {

std::shared_ptr<const tables::BridgeTable> table() {
  static const std::shared_ptr<const tables::BridgeTable> t = [] {
    tables::TableSpec s;
    s.theta_deg = 20;
    s.rmin_m = 0.0145e-3;
    s.rmax_m = 0.0435e-3;
    s.suctions_pa = {20e3};
    s.gamma_n_per_m = 0.073;
    s.rel_accuracy = 1e-4;
    auto b = tables::BridgeTable::build(s, 2);
    if (!b) throw std::runtime_error("test table: build failed");
    return std::make_shared<const tables::BridgeTable>(std::move(*b));
  }();
  return t;
}

Scene wet_cloud(capillary::MeniscusMode mode) {
  CloudSpec spec;
  spec.particles = 300;
  spec.solid_fraction = 0.35;
  spec.seed = 5;
  Packing pk = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  SceneSettings set;
  set.capillary = capillary::CapillaryParams{20e3, 0.073, 20, mode, table()};
  Scene s(std::move(pk.particles), pk.cell, set);
  s.cell().set_velocity_gradient(-500.0 * Eigen::Matrix3d::Identity());
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same(const Scene& a, const Scene& b) {
  const Particles &p = a.particles(), &q = b.particles();
  ASSERT_EQ(p.id, q.id);
  EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.z, q.z));
  EXPECT_TRUE(same_bits(p.vx, q.vx) && same_bits(p.vy, q.vy) && same_bits(p.vz, q.vz));
  EXPECT_TRUE(same_bits(p.fx, q.fx) && same_bits(p.fy, q.fy) && same_bits(p.fz, q.fz));
  EXPECT_TRUE(same_bits(p.tx, q.tx) && same_bits(p.ty, q.ty) && same_bits(p.tz, q.tz));
  EXPECT_EQ(a.last_measure().menisci, b.last_measure().menisci);
  ASSERT_EQ(a.pair_list().meniscus.size(), b.pair_list().meniscus.size());
  for (std::size_t k = 0; k < a.pair_list().meniscus.size(); ++k) {
    const capillary::Meniscus &m = a.pair_list().meniscus[k], &n = b.pair_list().meniscus[k];
    ASSERT_EQ(m.present, n.present) << "pair " << k;
    ASSERT_EQ(std::memcmp(&m.fstar, &n.fstar, sizeof m.fstar), 0) << "pair " << k;
  }
}

void restore_and_compare(capillary::MeniscusMode mode) {
  Scene a = wet_cloud(mode);
  a.run(1000);
  a.step(true);
  ASSERT_GT(a.last_measure().menisci, 0) << "the test needs menisci to carry";
  std::string error;
  std::optional<SceneState> st = deserialize_scene_state(serialize_scene_state(a.state()), &error);
  ASSERT_TRUE(st) << error;
  ASSERT_TRUE(st->settings.capillary);
  EXPECT_FALSE(st->settings.capillary->table) << "a serialized state carries no table";
  EXPECT_THROW(Scene{*st}, std::invalid_argument) << "a wet state without its table must be refused";
  st->settings.capillary->table = table();
  Scene b(std::move(*st));
  for (int k = 0; k < 1500; ++k) {
    const bool measure = k % 50 == 49;
    a.step(measure);
    b.step(measure);
    if (measure) {
      expect_same(a, b);
      if (::testing::Test::HasFailure()) FAIL() << "diverged at step " << a.steps_done();
    }
  }
}

TEST(WetSceneState, RestoredSceneStepsOnBitIdenticallyDefaultMode) {
  restore_and_compare(capillary::MeniscusMode::contacts_then_stretched);
}
TEST(WetSceneState, RestoredSceneStepsOnBitIdenticallyAllAdmissible) {
  restore_and_compare(capillary::MeniscusMode::all_admissible);
}

}  // namespace
}  // namespace pendular::dem
