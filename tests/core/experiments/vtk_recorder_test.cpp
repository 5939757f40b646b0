// experiments/vtk_recorder.h: the bounds a daemon puts on one job's VTK output (max_records,
// max_bytes) stop the run with VtkLimitReached before the series grows past them, and the
// recorder lists the files it wrote with their total size as they are on disk.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dem/scene.h"
#include "experiments/vtk_recorder.h"

namespace pendular::experiments {
namespace {

constexpr double kR = 25e-6;

dem::Scene two_spheres() {
  dem::Particles p;
  p.add(0.1e-3, 0.1e-3, 0.1e-3, kR, 2650.0);
  p.add(0.3e-3, 0.3e-3, 0.3e-3, kR, 2650.0);
  dem::SceneSettings s;
  s.law = dem::ContactLaw::linear;
  s.neighbor.skin_m = 2e-6;
  s.neighbor.sort_particles = false;
  return dem::Scene(std::move(p), dem::PeriodicCell::box(0.4e-3, 0.4e-3, 0.4e-3), s);
}

std::filesystem::path fresh_dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

const RecordPoint kAtRest{"compaction", 0.0, true, false};

TEST(VtkRecorder, ListsItsFilesAndTheirSize) {
  const auto dir = fresh_dir("pendular-vtk-recorder-files");
  Observer inner;
  VtkOutput out;
  out.dir = dir.string();
  VtkRecorder rec(inner, out);
  dem::Scene scene = two_spheres();
  for (int k = 0; k < 2; ++k) {
    scene.step(true);
    rec.on_record(scene, kAtRest);
  }
  const auto files = rec.files();
  ASSERT_EQ(files.size(), 2u * 4 + 4);
  EXPECT_EQ(files.front(), "particles_0000.vtu");
  EXPECT_EQ(files.back(), "cell.pvd");
  std::uint64_t on_disk = 0;
  for (const auto& f : files) on_disk += std::filesystem::file_size(dir / f);
  EXPECT_EQ(rec.bytes(), on_disk);
  std::filesystem::remove_all(dir);
}

TEST(VtkRecorder, StopsAtItsRecordLimit) {
  const auto dir = fresh_dir("pendular-vtk-recorder-records");
  Observer inner;
  VtkOutput out;
  out.dir = dir.string();
  out.max_records = 2;
  VtkRecorder rec(inner, out);
  dem::Scene scene = two_spheres();
  rec.on_record(scene, kAtRest);
  rec.on_record(scene, kAtRest);
  try {
    rec.on_record(scene, kAtRest);
    FAIL() << "a third record was written";
  } catch (const VtkLimitReached& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 2 records"), std::string::npos) << e.what();
  }
  EXPECT_EQ(rec.records().size(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir / "particles_0002.vtu"));
  std::filesystem::remove_all(dir);
}

TEST(VtkRecorder, StopsBeforeTheByteLimitWouldBePassed) {
  const auto dir = fresh_dir("pendular-vtk-recorder-bytes");
  dem::Scene scene = two_spheres();
  std::uint64_t one = 0;
  {
    Observer inner;
    VtkOutput out;
    out.dir = (dir / "probe").string();
    VtkRecorder probe(inner, out);
    probe.on_record(scene, kAtRest);
    one = probe.bytes();
  }
  Observer inner;
  VtkOutput out;
  out.dir = (dir / "bounded").string();
  out.max_bytes = one + one / 2;  // room for one record, not for two
  VtkRecorder rec(inner, out);
  rec.on_record(scene, kAtRest);
  EXPECT_THROW(rec.on_record(scene, kAtRest), VtkLimitReached);
  EXPECT_EQ(rec.records().size(), 1u);
  EXPECT_LE(rec.bytes(), out.max_bytes);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pendular::experiments
