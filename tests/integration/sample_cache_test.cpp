// The daemon's prepared-sample cache end to end: triaxial jobs of one sample, preparation and
// sigma3 prepare it once (the log says which job stored it and which started from it), a job from
// the cache gives the same results as the same spec on a fresh daemon, and a damaged stored sample
// or a full disk costs a preparation, never a job.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "pendular/v1/experiments.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
namespace fs = std::filesystem;
namespace v1 = pendular::v1;

std::unique_ptr<v1::ExperimentService::Stub> stub(const Daemon& d) {
  return v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
}

std::unique_ptr<grpc::ClientContext> ctx(int seconds = 60) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

// A small triaxial, wet (theta given) or dry: a few seconds of work.
v1::ExperimentSpec triaxial(std::optional<double> theta_deg, int particles = 200, double max_strain = 0.01) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(particles);
  s.mutable_scene()->set_seed(3);
  if (theta_deg) {
    s.mutable_fluid()->set_theta_deg(*theta_deg);
    s.mutable_fluid()->set_suction_pa(20e3);
  }
  s.mutable_triaxial()->set_confining_pa(20e3);
  s.mutable_triaxial()->set_max_axial_strain(max_strain);
  return s;
}

std::string submit(const Daemon& d, const v1::ExperimentSpec& spec) {
  v1::SubmitExperimentRequest req;
  *req.mutable_spec() = spec;
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return resp.id();
}

// Follows WatchJob to the job's end (or until `until` says stop); returns the last state, and
// every phase seen in `phases` when given.
std::string watch(const Daemon& d, const std::string& id, std::vector<std::string>* phases = nullptr,
                  const std::function<bool(const v1::JobProgress&)>& until = nullptr) {
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(600));
  v1::WatchJobRequest req;
  req.set_id(id);
  auto reader = stub(d)->WatchJob(&c, req);
  v1::JobProgress p;
  std::string state;
  while (reader->Read(&p)) {
    state = p.state();
    if (phases && !p.phase().empty() && (phases->empty() || phases->back() != p.phase())) phases->push_back(p.phase());
    if (until && until(p)) {
      c.TryCancel();
      break;
    }
  }
  reader->Finish();
  return state;
}

// The results with what differs between two runs of one spec cleared: the wall time and the rate
// derived from it. Everything else must be the same bits.
std::string results_without_timing(const Daemon& d, const std::string& id) {
  v1::GetResultsRequest req;
  req.set_id(id);
  req.set_page_size(100000);
  v1::GetResultsResponse r;
  auto c = ctx();
  auto st = stub(d)->GetResults(c.get(), req, &r);
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_GT(r.series_size(), 5);
  r.mutable_summary()->clear_wall_s();
  r.mutable_summary()->clear_particle_steps_per_s();
  return r.SerializeAsString();
}

// The log line that says where job `id`'s prepared sample came from, or "".
std::string sample_line(const Daemon& d, const std::string& id) {
  const std::string log = d.stderr_text();
  const std::regex line("job " + id + ": prepared sample: (cached|fresh, stored|fresh, not stored) [0-9a-f]{16}");
  std::smatch m;
  return std::regex_search(log, m, line) ? m[1].str() : std::string();
}

TEST(SampleCache, ASecondThetaStartsFromTheFirstJobsSampleWithTheSameResultsAsAFreshDaemon) {
  Daemon d({"--workers", "1"});
  const std::string first = submit(d, triaxial(20.0));
  ASSERT_EQ(watch(d, first), "succeeded");
  EXPECT_EQ(sample_line(d, first), "fresh, stored") << d.stderr_text();
  const std::string second = submit(d, triaxial(50.0));
  std::vector<std::string> phases;
  ASSERT_EQ(watch(d, second, &phases), "succeeded");
  EXPECT_EQ(sample_line(d, second), "cached") << d.stderr_text();
  // A watcher sees it too: no compaction, the cached sample, then wetting and loading.
  EXPECT_EQ(std::count(phases.begin(), phases.end(), "compaction"), 0);
  EXPECT_NE(std::find(phases.begin(), phases.end(), "cached sample"), phases.end());
  // The dry test of the same sample starts from it as well.
  const std::string dry = submit(d, triaxial(std::nullopt));
  ASSERT_EQ(watch(d, dry), "succeeded");
  EXPECT_EQ(sample_line(d, dry), "cached") << d.stderr_text();

  Daemon fresh({"--workers", "1"});
  const std::string again = submit(fresh, triaxial(50.0));
  ASSERT_EQ(watch(fresh, again), "succeeded");
  EXPECT_EQ(sample_line(fresh, again), "fresh, stored");
  EXPECT_EQ(results_without_timing(d, second), results_without_timing(fresh, again))
      << "a job from the cache reports what the same spec reports prepared anew";
  const std::string dry_again = submit(fresh, triaxial(std::nullopt));
  ASSERT_EQ(watch(fresh, dry_again), "succeeded");
  EXPECT_EQ(results_without_timing(d, dry), results_without_timing(fresh, dry_again));
}

TEST(SampleCache, NoSampleCachePreparesEveryJobAnew) {
  Daemon d({"--workers", "1", "--no-sample-cache"});
  for (int k = 0; k < 2; ++k) {
    const std::string id = submit(d, triaxial(std::nullopt));
    ASSERT_EQ(watch(d, id), "succeeded");
    EXPECT_EQ(sample_line(d, id), "") << d.stderr_text();
  }
  EXPECT_EQ(d.stderr_text().find("prepared sample"), std::string::npos) << d.stderr_text();
}

// Flips a byte of every stored sample through SQLite, as a damaged disk would (the row checksum
// is left as it was).
void damage_samples(const std::string& db_path) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  sqlite3_busy_timeout(db, 5000);
  char* err = nullptr;
  const int rc = sqlite3_exec(db,
                              "UPDATE prepared_samples SET bytes = substr(bytes, 1, length(bytes) / 2) || x'00' || "
                              "substr(bytes, length(bytes) / 2 + 2)",
                              nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  EXPECT_EQ(sqlite3_changes(db), 1);
  sqlite3_close(db);
}

TEST(SampleCache, ADamagedStoredSampleIsLoggedPreparedAnewAndStoredOver) {
  Daemon d({"--workers", "1"});
  const std::string first = submit(d, triaxial(std::nullopt));
  ASSERT_EQ(watch(d, first), "succeeded");
  const std::string want = results_without_timing(d, first);
  damage_samples(d.data_dir() + "/pendular.db");
  const std::string second = submit(d, triaxial(std::nullopt));
  ASSERT_EQ(watch(d, second), "succeeded");
  EXPECT_NE(d.stderr_text().find("job " + second + ": prepared sample"), std::string::npos);
  EXPECT_NE(d.stderr_text().find("is unusable (the stored row fails its checksum); preparing anew"), std::string::npos)
      << d.stderr_text();
  EXPECT_EQ(sample_line(d, second), "fresh, stored");
  EXPECT_EQ(results_without_timing(d, second), want);
  const std::string third = submit(d, triaxial(std::nullopt));
  ASSERT_EQ(watch(d, third), "succeeded");
  EXPECT_EQ(sample_line(d, third), "cached") << "the fresh sample replaced the damaged one";
  EXPECT_EQ(results_without_timing(d, third), want);
  EXPECT_EQ(d.stop(SIGTERM, 10), 0);
  // --clear-sample-cache empties the table at start: the next job prepares anew.
  Daemon cleared({"--workers", "1", "--clear-sample-cache"}, d.data_dir());
  EXPECT_NE(cleared.stderr_text().find("--clear-sample-cache: deleted 1 prepared sample(s)"), std::string::npos)
      << cleared.stderr_text();
  const std::string fourth = submit(cleared, triaxial(std::nullopt));
  ASSERT_EQ(watch(cleared, fourth), "succeeded");
  EXPECT_EQ(sample_line(cleared, fourth), "fresh, stored");
  EXPECT_EQ(cleared.stop(SIGTERM, 10), 0);
}

// A small tmpfs as the data directory, full while a job stores its prepared sample.
TEST(SampleCache, ASampleThatDoesNotFitIsAWarningAndTheJobStillSucceeds) {
  std::string t = "/tmp/pendular-samplefull-XXXXXX";
  ASSERT_NE(::mkdtemp(t.data()), nullptr);
  const std::string dir = t;
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=16m") != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(dir);
    GTEST_SKIP() << "cannot mount a tmpfs for the disk-full test (" << why << "); it needs root";
  }
  struct Unmount {
    std::string dir;
    ~Unmount() {
      ::umount2(dir.c_str(), MNT_DETACH);
      fs::remove_all(dir);
    }
  } unmount{dir};
  const auto fill = [&] {
    std::ofstream f(dir + "/filler", std::ios::binary | std::ios::app);
    const std::string block(64 * 1024, '\0');
    for (int k = 0; k < 4096 && f; ++k) f.write(block.data(), static_cast<std::streamsize>(block.size())), f.flush();
    std::ofstream g(dir + "/filler2", std::ios::binary);
    for (int k = 0; k < 65536 && g; ++k) g.put('\0'), g.flush();
  };
  Daemon d({"--workers", "1"}, dir);
  // A long enough loading that the disk is free again before the results are written.
  const std::string id = submit(d, triaxial(std::nullopt, 400, 0.05));
  watch(d, id, nullptr, [](const v1::JobProgress& p) { return p.phase() == "compaction" && p.step() > 0; });
  fill();
  for (int k = 0; k < 1200 && sample_line(d, id).empty(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  fs::remove(dir + "/filler");
  fs::remove(dir + "/filler2");
  EXPECT_EQ(sample_line(d, id), "fresh, not stored") << d.stderr_text();
  EXPECT_NE(d.stderr_text().find("(disk full: " + dir + ")"), std::string::npos) << d.stderr_text();
  EXPECT_EQ(watch(d, id), "succeeded") << d.stderr_text();
  const std::string next = submit(d, triaxial(std::nullopt, 400, 0.05));
  EXPECT_EQ(watch(d, next), "succeeded");
  EXPECT_EQ(sample_line(d, next), "fresh, stored") << "nothing was stored for it to find";
  EXPECT_EQ(d.stop(SIGTERM, 10), 0) << "never aborted";
}

}  // namespace
