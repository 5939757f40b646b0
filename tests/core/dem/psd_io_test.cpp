// Size distribution sampling, reproducibility, and the xyzr packing format.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/loose_cloud.h"
#include "dem/packing_io.h"
#include "dem/psd.h"

namespace pendular::dem {
namespace {

TEST(Psd, PaperDefaultBoundsAndMassMedian) {
  const auto psd = ParticleSizeDistribution::paper_default();
  EXPECT_NEAR(psd.min_diameter_m(), 0.029e-3, 1e-12);
  EXPECT_NEAR(psd.max_diameter_m(), 0.087e-3, 1e-12);
  std::mt19937_64 rng(42);
  auto d = psd.sample_diameters_m(200000, rng);
  std::sort(d.begin(), d.end());
  // Mass-weighted median of the sample.
  double total = 0.0;
  for (double x : d) total += x * x * x;
  double acc = 0.0, d50 = 0.0;
  for (double x : d) {
    acc += x * x * x;
    if (acc >= 0.5 * total) { d50 = x; break; }
  }
  EXPECT_NEAR(d50, 0.058e-3, 0.01 * 0.058e-3);
  EXPECT_GE(d.front(), psd.min_diameter_m());
  EXPECT_LE(d.back(), psd.max_diameter_m());
  // Mass passing 0.0435 mm (a quarter of the range) should be 25 %.
  acc = 0.0;
  for (double x : d) if (x <= 0.0435e-3) acc += x * x * x;
  EXPECT_NEAR(acc / total, 0.25, 0.01);
}

TEST(Psd, ExplicitCurveAndValidation) {
  ParticleSizeDistribution psd({{10e-6, 0.0}, {20e-6, 0.5}, {40e-6, 1.0}});
  EXPECT_NEAR(psd.diameter_at_mass_fraction(0.5), 20e-6, 1e-15);
  EXPECT_NEAR(psd.diameter_at_mass_fraction(0.75), 30e-6, 1e-15);
  EXPECT_THROW(ParticleSizeDistribution({{10e-6, 0.0}, {5e-6, 1.0}}), std::invalid_argument);
  EXPECT_THROW(ParticleSizeDistribution({{10e-6, 0.1}, {20e-6, 1.0}}), std::invalid_argument);
}

TEST(LooseCloud, SeedReproducesAndNoOverlap) {
  CloudSpec spec;
  spec.particles = 400;
  spec.seed = 11;
  const auto psd = ParticleSizeDistribution::paper_default();
  const Packing a = make_loose_cloud(spec, psd), b = make_loose_cloud(spec, psd);
  ASSERT_EQ(a.particles.size(), 400u);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  spec.seed = 12;
  const Packing c = make_loose_cloud(spec, psd);
  EXPECT_NE(a.particles.x, c.particles.x);
  const double len = a.cell.h()(0, 0);
  EXPECT_NEAR(a.particles.total_volume_m3() / (len * len * len), 0.25, 1e-9);
  const auto wrapd = [len](double v) { return v - len * std::round(v / len); };
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    for (std::size_t j = i + 1; j < a.particles.size(); ++j) {
      const double dx = wrapd(a.particles.x[i] - a.particles.x[j]), dy = wrapd(a.particles.y[i] - a.particles.y[j]),
                   dz = wrapd(a.particles.z[i] - a.particles.z[j]);
      ASSERT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), a.particles.radius[i] + a.particles.radius[j]);
    }
}

TEST(PackingIo, RoundTrip) {
  CloudSpec spec;
  spec.particles = 50;
  const Packing a = make_loose_cloud(spec, ParticleSizeDistribution::paper_default());
  const std::string path = (std::filesystem::temp_directory_path() / "pendular_dem_roundtrip.xyzr").string();
  save_packing(path, a.cell, a.particles);
  const Packing b = load_packing(path);
  ASSERT_EQ(b.particles.size(), a.particles.size());
  EXPECT_NEAR(b.cell.h()(1, 1), a.cell.h()(1, 1), 1e-9 * a.cell.h()(1, 1));
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_NEAR(b.particles.x[i], a.particles.x[i], 1e-9 * a.cell.h()(0, 0));
    EXPECT_NEAR(b.particles.radius[i], a.particles.radius[i], 1e-9 * a.particles.radius[i]);
  }
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(b.particles.radius[0], 3);
  EXPECT_NEAR(b.particles.mass(0), m, 1e-12 * m);
  std::remove(path.c_str());
}

TEST(PackingIo, MalformedInputNamesTheLine) {
  const std::string path = (std::filesystem::temp_directory_path() / "pendular_dem_bad.xyzr").string();
  {
    std::ofstream f(path);
    f << "# cell 1e-3 1e-3 1e-3\n1e-4 1e-4 1e-4 2e-5\n1e-4 oops\n";
  }
  try {
    load_packing(path);
    FAIL() << "should throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(PackingIo, LoadsPeerBenchPacking) {
  const std::string path = std::string(PENDULAR_SHARED_DIR) + "/peer-bench/packings/dense_1000.xyzr";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "peer-bench packings not present at " << path;
  const Packing p = load_packing(path);
  EXPECT_EQ(p.particles.size(), 1000u);
  const double phi = p.particles.total_volume_m3() / p.cell.volume_m3();
  EXPECT_NEAR(phi, 0.61, 0.02);  // the README states solid fraction 0.61
}

}  // namespace
}  // namespace pendular::dem
