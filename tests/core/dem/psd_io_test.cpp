// Size distribution sampling, reproducibility, and the xyzr packing format.
#include <array>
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


// A LAMMPS data file of atom_style sphere: box moved to the origin, tilt factors, atoms in id
// order, the file's density reported (not applied), other sections skipped.
TEST(PackingIo, ParsesLammpsSphereData) {
  const std::string text =
      "LAMMPS data file via write_data\n\n3 atoms\n1 atom types\n\n"
      "-1e-4 3e-4 xlo xhi\n0 4e-4 ylo yhi\n1e-4 5e-4 zlo zhi\n1e-5 0 0 xy xz yz\n\n"
      "Atoms # sphere\n\n"
      "7 1 4e-5 2500 0 1e-4 2e-4 0 0 0\n"
      "2 1 6e-5 2500 1e-4 1e-4 2e-4 0 0 1\n"
      "5 1 5e-5 2500 2e-4 3e-4 4e-4\n\n"
      "Velocities\n\n7 0 0 0 0 0 0\n2 0 0 0 0 0 0\n5 0 0 0 0 0 0\n";
  const Packing p = parse_packing(text, "t.data", 2650.0);
  ASSERT_EQ(p.particles.size(), 3u);
  EXPECT_TRUE(p.lammps);
  ASSERT_TRUE(p.file_density_kg_m3);
  EXPECT_EQ(*p.file_density_kg_m3, 2500.0);
  EXPECT_EQ(p.source, (std::vector<std::int64_t>{2, 5, 7}));  // id order
  EXPECT_EQ(p.name_of(2), "atom 7");
  EXPECT_DOUBLE_EQ(p.particles.radius[0], 3e-5);
  EXPECT_DOUBLE_EQ(p.particles.x[0], 2e-4);   // 1e-4 - xlo
  EXPECT_DOUBLE_EQ(p.particles.z[0], 1e-4);   // 2e-4 - zlo
  EXPECT_DOUBLE_EQ(p.cell.h()(0, 0), 4e-4);
  EXPECT_DOUBLE_EQ(p.cell.h()(0, 1), 1e-5);   // xy
  EXPECT_DOUBLE_EQ(p.cell.h()(2, 2), 4e-4);
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(3e-5, 3);
  EXPECT_NEAR(p.particles.mass(0), m, 1e-12 * m);
}

TEST(PackingIo, LammpsErrorsNameTheLine) {
  const std::string head = "title\n2 atoms\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n0 1e-3 zlo zhi\n\n";
  const auto error = [](const std::string& text) {
    try {
      parse_packing(text, "f.data");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(head + "Atoms # atomic\n\n1 1 0 0 0\n2 1 0 0 0\n").find("f.data:7: atom style 'atomic'"),
            std::string::npos);
  EXPECT_NE(error(head + "Atoms # sphere\n\n1 1 0 2650 0 0 0\n2 1 1e-5 2650 0 0 0\n").find("f.data:9: atom 1: diameter"),
            std::string::npos);
  EXPECT_NE(error(head + "Atoms\n\n1 1 1e-5 2650 0 0 0\n").find("holds 1 of 2 atoms"), std::string::npos);
  EXPECT_NE(error(head + "Atoms\n\n1 1 1e-5 2650 0 0 0\n1 1 1e-5 2650 1e-4 0 0\n").find("atom id 1 twice"),
            std::string::npos);
  EXPECT_NE(error(head + "Atoms\n\n1 1 1e-5 2650 0 0 0\n2 1 1e-5 1000 1e-4 0 0\n").find("one material"),
            std::string::npos);
  EXPECT_NE(error("hello\nworld\n").find("nor a LAMMPS data file"), std::string::npos);
  EXPECT_NE(error("").find("empty file"), std::string::npos);
}

TEST(PackingIo, LoadsPeerBenchLammpsFileAsTheXyzrTwin) {
  const std::string dir = std::string(PENDULAR_SHARED_DIR) + "/peer-bench/packings/";
  if (!std::filesystem::exists(dir + "pack_1000.data")) GTEST_SKIP() << "peer-bench packings not present at " << dir;
  const Packing a = load_packing(dir + "pack_1000.data"), b = load_packing(dir + "dense_1000.xyzr");
  ASSERT_EQ(a.particles.size(), 1000u);
  // The README: the same packings in both formats. Same cell, same solid volume.
  EXPECT_NEAR(a.cell.volume_m3(), b.cell.volume_m3(), 1e-6 * b.cell.volume_m3());
  EXPECT_NEAR(a.particles.total_volume_m3(), b.particles.total_volume_m3(), 1e-6 * b.particles.total_volume_m3());
  EXPECT_EQ(check_packing(a, 0.25), std::nullopt);
}

// The checker: outside the cell, deep overlaps across the periodic boundary, and a clean packing.
TEST(PackingCheck, NamesTheFirstProblem) {
  const auto packing = [](std::vector<std::array<double, 4>> rows) {
    std::string t = "# cell 1e-3 1e-3 1e-3\n";
    for (const auto& r : rows)
      t += std::to_string(r[0]) + " " + std::to_string(r[1]) + " " + std::to_string(r[2]) + " " + std::to_string(r[3]) + "\n";
    return parse_packing(t, "p.xyzr");
  };
  EXPECT_EQ(check_packing(packing({{1e-4, 1e-4, 1e-4, 5e-5}, {3e-4, 1e-4, 1e-4, 5e-5}}), 0.25), std::nullopt);
  const auto outside = check_packing(packing({{1e-4, 1e-4, 1e-4, 5e-5}, {1.2e-3, 5e-4, 5e-4, 5e-5}}), 0.25);
  ASSERT_TRUE(outside);
  EXPECT_NE(outside->find("line 3: centre"), std::string::npos) << *outside;
  // 2e-5 from x = 0 and 1e-3 - 2e-5: 4e-5 apart through the boundary, radii 5e-5: overlap 1.2 R.
  const auto deep = check_packing(packing({{2e-5, 5e-4, 5e-4, 5e-5}, {9.8e-4, 5e-4, 5e-4, 5e-5}, {5e-4, 5e-4, 5e-4, 5e-5}}), 0.25);
  ASSERT_TRUE(deep);
  EXPECT_NE(deep->find("line 2 and line 3 overlap by 1.2 of the smaller radius"), std::string::npos) << *deep;
  // A shallow overlap passes a loose bound and fails a tight one.
  const Packing shallow = packing({{1e-4, 1e-4, 1e-4, 5e-5}, {1.95e-4, 1e-4, 1e-4, 5e-5}});
  EXPECT_EQ(check_packing(shallow, 0.25), std::nullopt);
  EXPECT_TRUE(check_packing(shallow, 0.05));
}

TEST(PackingIo, MedianDiameterByMass) {
  Particles p;
  p.add(0, 0, 0, 1e-5, 2650);  // mass 1
  p.add(0, 0, 0, 2e-5, 2650);  // mass 8: holds most of the mass
  EXPECT_DOUBLE_EQ(median_diameter_m(p), 4e-5);
}

}  // namespace
}  // namespace pendular::dem
