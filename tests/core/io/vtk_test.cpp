// core/io: the VTK XML pieces (base64 bodies, array checks, atomic writes) and the scene frame:
// wrapped centres, pairs across the periodic boundary drawn to the nearest image, contact forces.
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "dem/scene.h"
#include "io/vtk_frame.h"
#include "io/vtk_series.h"
#include "io/vtk_xml.h"

namespace pendular::io {
namespace {

std::string b64(std::string_view s) { return base64(s.data(), s.size()); }

TEST(VtkXml, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

TEST(VtkXml, ArrayOfTheWrongLengthIsRefused) {
  UnstructuredPiece p;
  p.points = {0, 0, 0, 1, 1, 1};
  p.connectivity = {0, 1};
  p.offsets = {1, 2};
  p.types = {kVtkVertex, kVtkVertex};
  DataArray a;
  a.name = "radius";
  a.f64 = {1.0};  // two points, one value
  p.point_data.push_back(a);
  EXPECT_THROW(unstructured_grid_xml(p), std::invalid_argument);
  p.point_data[0].f64 = {1.0, 2.0};
  const std::string xml = unstructured_grid_xml(p);
  EXPECT_NE(xml.find("NumberOfPoints=\"2\" NumberOfCells=\"2\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"radius\""), std::string::npos);
}

TEST(VtkXml, WriteErrorNamesTheFile) {
  const std::string path = "/nonexistent-dir-for-vtk-test/particles_0000.vtu";
  try {
    write_file_atomically(path, "x");
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-for-vtk-test/"), std::string::npos) << e.what();
    EXPECT_EQ(e.error_number(), ENOENT);  // the system's reason, for a caller to tell a full disk apart
  }
}

constexpr double kR = 25e-6;

dem::SceneSettings settings() {
  dem::SceneSettings s;
  s.law = dem::ContactLaw::linear;
  s.local_damping = 0.0;
  s.neighbor.skin_m = 2e-6;
  s.neighbor.sort_particles = false;
  return s;
}

// Two spheres overlapping across the x = 0 face: the contact line runs from the first particle's
// wrapped centre to the nearest image of the second, so its length is the centre distance.
TEST(VtkFrame, PairAcrossTheBoundaryIsDrawnToTheNearestImage) {
  const double len = 0.4e-3, overlap = 1e-7;
  dem::Particles p;
  p.add(0.5 * (2 * kR - overlap) - 1e-9, 0.2e-3, 0.2e-3, kR, 2650.0);
  p.add(len - 0.5 * (2 * kR - overlap) - 1e-9, 0.2e-3, 0.2e-3, kR, 2650.0);
  p.add(0.2e-3, 0.2e-3, 0.2e-3, kR, 2650.0);  // alone
  dem::Scene s(std::move(p), dem::PeriodicCell::box(len, len, len), settings());
  s.step(true);
  // Move a particle out of the cell without a rebuild: its record is wrapped back.
  s.particles().x[s.index_of(2)] += len;
  const FramePieces f = frame_pieces(s, {s.steps_done(), s.time_s(), 0.0, 0.0, "test"});
  ASSERT_EQ(f.particles.points.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) {
    EXPECT_GE(f.particles.points[k], 0.0);
    EXPECT_LT(f.particles.points[k], len);
  }
  ASSERT_EQ(f.contacts_count, 1u);
  ASSERT_EQ(f.contacts.points.size(), 6u);
  const auto& q = f.contacts.points;
  const double d = std::sqrt((q[3] - q[0]) * (q[3] - q[0]) + (q[4] - q[1]) * (q[4] - q[1]) + (q[5] - q[2]) * (q[5] - q[2]));
  // The minimum-image distance of the two, computed here directly (the step moved them a little).
  const auto& P = s.particles();
  const std::size_t ia = s.index_of(0), ib = s.index_of(1);
  double dx = P.x[ib] - P.x[ia];
  dx -= len * std::round(dx / len);
  const double dmin = std::sqrt(dx * dx + (P.y[ib] - P.y[ia]) * (P.y[ib] - P.y[ia]) + (P.z[ib] - P.z[ia]) * (P.z[ib] - P.z[ia]));
  EXPECT_NEAR(d, dmin, 1e-15);
  EXPECT_LT(d, 2 * kR);
  // The elastic normal force kn * overlap, kn = 2 Y R R / (R + R).
  const DataArray* fn = nullptr;
  for (const auto& a : f.contacts.cell_data)
    if (a.name == "normal_force") fn = &a;
  ASSERT_NE(fn, nullptr);
  const double kn = 50e6 * kR;
  EXPECT_NEAR(fn->f64[0], kn * (2 * kR - dmin), 1e-9 * kn * overlap);
  // Coordination per particle: 1, 1, 0.
  for (const auto& a : f.particles.point_data)
    if (a.name == "coordination") {
      EXPECT_EQ(a.i32[0] + a.i32[1] + a.i32[2], 2);
    }
  EXPECT_EQ(f.menisci_count, 0u);  // dry
  EXPECT_EQ(f.cell.types.size(), 12u);
}

TEST(VtkSeries, WritesEveryKindAndListsThemInThePvd) {
  const auto dir = std::filesystem::temp_directory_path() / ("pendular-vtk-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  dem::Particles p;
  p.add(0.1e-3, 0.1e-3, 0.1e-3, kR, 2650.0);
  p.add(0.3e-3, 0.3e-3, 0.3e-3, kR, 2650.0);
  dem::Scene s(std::move(p), dem::PeriodicCell::box(0.4e-3, 0.4e-3, 0.4e-3), settings());
  VtkSeries series(dir.string());
  for (int k = 0; k < 3; ++k) {
    s.step(true);
    const RecordSummary r = series.write(s, {s.steps_done(), s.time_s(), 0.001 * k, 0.0, "loading"});
    EXPECT_EQ(r.index, static_cast<std::size_t>(k));
    EXPECT_EQ(r.particles, 2u);
  }
  for (const char* kind : {"particles", "contacts", "menisci", "cell"}) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::filesystem::exists(dir / record_file_name(kind, k))) << kind << k;
    std::ifstream in(dir / (std::string(kind) + ".pvd"));
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find(record_file_name(kind, 2)), std::string::npos) << kind;
    EXPECT_NE(text.str().find("strain=\"0.002\""), std::string::npos) << text.str();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "particles_0000.vtu.tmp"));
  // A file where the directory should be: refused with its name.
  std::ofstream(dir / "plain-file") << "x";
  EXPECT_THROW(VtkSeries((dir / "plain-file").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pendular::io
