// A spec's own packing (spec_packing.h), its VTK interval (vtk_output.h) and the daemon's kept VTK
// files (job_vtk_files.h): the size limit and the parse errors name scene.packing, the content is
// left out of specs handed back, bad intervals name outputs.vtk_interval, and a kept file or
// manifest that changed is VtkFilesLost naming it.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "experiment_spec.h"
#include "job_vtk_files.h"
#include "spec_packing.h"
#include "vtk_output.h"

namespace {

namespace srv = pendular::server;
namespace v1 = pendular::v1;

// A loose 5 x 5 x 5 lattice: 125 spheres of radius 0.1 mm, 0.3 mm apart.
std::string lattice() {
  std::string s = "# cell 1.5e-3 1.5e-3 1.5e-3\n";
  char line[128];
  for (int i = 0; i < 125; ++i) {
    std::snprintf(line, sizeof line, "%.6e %.6e %.6e 1e-4\n", (i % 5 + 0.5) * 3e-4, (i / 5 % 5 + 0.5) * 3e-4,
                  (i / 25 + 0.5) * 3e-4);
    s += line;
  }
  return s;
}

v1::ExperimentSpec with_packing(const std::string& content) {
  v1::ExperimentSpec s;
  s.mutable_triaxial();
  s.mutable_scene()->mutable_packing()->set_content(content);
  s.mutable_scene()->mutable_packing()->set_name("mine.xyzr");
  return srv::with_defaults(s);
}

TEST(ScenePacking, ALatticeIsTakenWithItsOwnCount) {
  const auto s = with_packing(lattice());
  EXPECT_EQ(s.scene().particles(), 0) << "no default count beside a packing";
  EXPECT_FALSE(srv::validate(s, {}).has_value());
  const auto iso = srv::to_isotropic(s);
  ASSERT_TRUE(iso.sample.packing);
  EXPECT_EQ(iso.sample.particles, 125u);
}

TEST(ScenePacking, OverTheLimitIsRefusedNamingTheLimit) {
  srv::ExperimentLimits limits;
  limits.max_packing_bytes = 1000;
  const auto e = srv::validate(with_packing(lattice()), limits);
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(e->resource);
  EXPECT_EQ(e->field, "scene.packing.content");
  EXPECT_NE(e->message.find("--max-packing-mb"), std::string::npos) << e->message;
  EXPECT_NE(e->message.find(std::to_string(lattice().size()) + " bytes"), std::string::npos) << e->message;
}

TEST(ScenePacking, BadPackingsNameTheFieldAndWhatIsWrong) {
  const struct {
    std::string content, words;
  } cases[] = {
      {"", "empty"},
      {"# cell 1e-3 1e-3 1e-3\n1e-4 2e-4 x 1e-4\n", "mine.xyzr:2"},
      {lattice() + "7.5e-4 7.5e-4 7.6e-4 1e-4\n", "overlap"},
      {lattice() + "2e-3 1e-4 1e-4 1e-5\n", "cell"},
      {"# cell 1e-3 1e-3 1e-3\n1e-4 1e-4 1e-4 1e-4\n", "[50, 2000000] particles"},
  };
  for (const auto& c : cases) {
    const auto e = srv::validate(with_packing(c.content), {});
    ASSERT_TRUE(e.has_value()) << c.words;
    EXPECT_FALSE(e->resource) << e->message;
    EXPECT_EQ(e->field.rfind("scene.packing", 0), 0u) << e->message;
    EXPECT_NE(e->message.find(c.words), std::string::npos) << e->message;
  }
}

TEST(ScenePacking, SpecsHandedBackLeaveTheContentOut) {
  auto s = with_packing("123456789");
  srv::leave_out_packing_content(&s);
  EXPECT_TRUE(s.scene().packing().content().empty());
  EXPECT_EQ(s.scene().packing().content_bytes(), 9);
  EXPECT_EQ(s.scene().packing().content_crc32(), 0xCBF43926u);  // the CRC-32 check value
}

TEST(VtkInterval, ItsRangeDependsOnTheProtocol) {
  auto tri = srv::with_defaults([] {
    v1::ExperimentSpec s;
    s.mutable_triaxial();
    return s;
  }());
  auto iso = srv::with_defaults([] {
    v1::ExperimentSpec s;
    s.mutable_isotropic();
    return s;
  }());
  for (double bad : {-0.01, 0.7, std::nan(""), std::numeric_limits<double>::infinity()}) {
    tri.mutable_outputs()->set_vtk_interval(bad);
    const auto e = srv::validate(tri, {});
    ASSERT_TRUE(e.has_value()) << bad;
    EXPECT_EQ(e->field, "outputs.vtk_interval") << e->message;
    EXPECT_FALSE(e->resource);
  }
  tri.mutable_outputs()->set_vtk_interval(0.01);
  EXPECT_FALSE(srv::validate(tri, {}).has_value());
  // A bound: the prepared sample, 0 .. 0.2 by 0.01 (21, one fewer if 0.2 / 0.01 rounds below 20), the last.
  EXPECT_GE(srv::triaxial_vtk_records(tri), 22);
  EXPECT_LE(srv::triaxial_vtk_records(tri), 23);
  tri.mutable_outputs()->set_vtk_interval(1e-4);
  const auto many = srv::validate(tri, {});
  ASSERT_TRUE(many.has_value());
  EXPECT_TRUE(many->resource);
  EXPECT_NE(many->message.find("--max-vtk-records"), std::string::npos) << many->message;
  EXPECT_EQ(many->message.rfind("outputs.vtk_interval 0.0001 asks for", 0), 0u) << "starts with its field";
  iso.mutable_outputs()->set_vtk_interval(2.5);
  const auto frac = srv::validate(iso, {});
  ASSERT_TRUE(frac.has_value());
  EXPECT_EQ(frac->field, "outputs.vtk_interval");
  iso.mutable_outputs()->set_vtk_interval(500);
  EXPECT_FALSE(srv::validate(iso, {}).has_value());
  EXPECT_EQ(srv::vtk_output_of(iso, "d", 7, 9).every_steps, 500);
}

TEST(JobVtkFiles, AChangedFileOrManifestIsLostNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / ("pendular-job-vtk-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "particles_0000.vtu") << "<VTKFile/>";
  std::ofstream(dir / "particles.pvd") << "";
  srv::keep_vtk_files(dir.string(), "j-1", {"particles_0000.vtu", "particles.pvd"});
  const auto m = srv::read_vtk_manifest(dir.string(), "j-1");
  ASSERT_EQ(m.files_size(), 2);
  EXPECT_EQ(m.files(0).size(), 10);
  EXPECT_EQ(m.files(1).size(), 0);
  for (const auto& f : m.files()) EXPECT_NO_THROW(srv::checked_vtk_file(dir.string(), f));
  EXPECT_THROW(srv::read_vtk_manifest(dir.string(), "j-2"), srv::VtkFilesLost) << "another job's manifest";
  std::ofstream(dir / "particles_0000.vtu") << "<VTKFile/X";  // same size, other bytes
  try {
    srv::checked_vtk_file(dir.string(), m.files(0));
    ADD_FAILURE() << "a changed file was served";
  } catch (const srv::VtkFilesLost& e) {
    EXPECT_NE(std::string(e.what()).find("particles_0000.vtu is damaged: CRC-32"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir / "particles.pvd");
  EXPECT_THROW(srv::checked_vtk_file(dir.string(), m.files(1)), srv::VtkFilesLost);
  {
    std::fstream f(dir / "manifest.pb", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-1, std::ios::end);
    f.put('\x7f');
  }
  EXPECT_THROW(srv::read_vtk_manifest(dir.string(), "j-1"), srv::VtkFilesLost);
  std::filesystem::remove(dir / "manifest.pb");
  try {
    srv::read_vtk_manifest(dir.string(), "j-1");
    ADD_FAILURE() << "no manifest, no error";
  } catch (const srv::VtkFilesLost& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
