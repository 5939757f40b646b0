// Protocols from a given packing: the one validator's rules (sample.packing, sample.particles,
// sample.as_prepared, the file's density) and runs that compact from it or start from it as it is.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "dem/packing_io.h"
#include "experiments/isotropic.h"
#include "experiments/triaxial.h"
#include "experiments/validate.h"

namespace pendular::experiments {
namespace {

// A 120-sphere sample compacted to 20 kPa, as a packing (what --save then --packing carries).
std::shared_ptr<const dem::Packing> prepared_packing() {
  static std::shared_ptr<const dem::Packing> cached = [] {
    IsotropicSpec s;
    s.sample.particles = 120;
    s.sample.seed = 3;
    s.pressure_pa = 20e3;
    NullObserver obs;
    IsotropicResult r = run_isotropic(s, obs);
    EXPECT_TRUE(r.converged);
    auto p = std::make_shared<dem::Packing>();
    p->cell = r.scene->cell();
    p->particles = r.scene->particles();
    return std::shared_ptr<const dem::Packing>(p);
  }();
  return cached;
}

TriaxialSpec from_packing(bool as_prepared, double confining_pa) {
  TriaxialSpec t;
  t.preparation.sample.packing = prepared_packing();
  t.preparation.sample.particles = t.preparation.sample.packing->particles.size();
  t.preparation.sample.as_prepared = as_prepared;
  t.confining_pa = confining_pa;
  t.max_axial_strain = 0.005;
  return t;
}

TEST(Packing, AsPreparedNeedsThePackingAtTheProtocolsStress) {
  const auto ok = check(from_packing(true, 20e3));
  EXPECT_EQ(ok, std::nullopt) << ok->message;
  const auto e = check(from_packing(true, 40e3));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field, "sample.as_prepared");
  EXPECT_NE(e->message.find("40000 Pa"), std::string::npos) << e->message;
  // Compacting from it to another stress is fine.
  EXPECT_EQ(check(from_packing(false, 40e3)), std::nullopt);
}

TEST(Packing, ValidatorNamesTheField) {
  TriaxialSpec t = from_packing(false, 20e3);
  t.preparation.sample.particles = 2000;  // not the packing's count
  EXPECT_EQ(check(t)->field, "sample.particles");
  t = from_packing(false, 20e3);
  t.preparation.sample.packing.reset();
  t.preparation.sample.as_prepared = true;
  t.preparation.sample.particles = 120;
  EXPECT_EQ(check(t)->field, "sample.as_prepared");
  // A file's own density must be the material's.
  t = from_packing(false, 20e3);
  auto p = std::make_shared<dem::Packing>(*prepared_packing());
  p->file_density_kg_m3 = 1000.0;
  t.preparation.sample.packing = p;
  EXPECT_EQ(check(t)->field, "material.density_kg_m3");
  // Two spheres at one place.
  p = std::make_shared<dem::Packing>(*prepared_packing());
  p->particles.x[1] = p->particles.x[0];
  p->particles.y[1] = p->particles.y[0];
  p->particles.z[1] = p->particles.z[0];
  t.preparation.sample.packing = p;
  const auto e = check(t);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field, "sample.packing");
  EXPECT_NE(e->message.find("particle 0 and particle 1 overlap"), std::string::npos) << e->message;
  // A wet triaxial's table is built for the packing's radii.
  t = from_packing(false, 20e3);
  t.fluid.enabled = true;
  t.fluid.suction_pa = 20e3;
  t.fluid.menisci = capillary::MeniscusMode::contacts_only;
  const DryRun d = dry_run(t);
  const auto [lo, hi] = std::minmax_element(prepared_packing()->particles.radius.begin(),
                                            prepared_packing()->particles.radius.end());
  ASSERT_TRUE(d.table);
  EXPECT_EQ(d.table->rmin_m, *lo);
  EXPECT_EQ(d.table->rmax_m, *hi);
}

TEST(Packing, TriaxialStartsFromThePackingAsPrepared) {
  NullObserver obs;
  const TriaxialResult r = run_triaxial(from_packing(true, 20e3), obs);
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.preparation.steps, 1);  // the measuring step at rest, no compaction
  EXPECT_NEAR(r.porosity_initial,
              1 - prepared_packing()->particles.total_volume_m3() / prepared_packing()->cell.volume_m3(), 1e-12);
  EXPECT_NEAR(r.records.front().sigma_lateral_x_pa, 20e3, 0.05 * 20e3);
}

}  // namespace
}  // namespace pendular::experiments
