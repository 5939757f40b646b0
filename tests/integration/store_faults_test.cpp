// Storage faults against a real pendulard: a database emptied or deleted, its
// WAL deleted after kill -9, bytes corrupted inside it, the disk filling up
// while jobs run and on submit. None may lose or change data silently, and
// the daemon never aborts.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "pendular/v1/experiments.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::pendulard_path;
using pendular::testing::run;
namespace v1 = pendular::v1;
namespace fs = std::filesystem;

std::unique_ptr<v1::ExperimentService::Stub> stub(const Daemon& d) {
  return v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
}

std::unique_ptr<grpc::ClientContext> ctx(int seconds = 60) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

v1::ExperimentSpec small_triaxial(int particles, double max_strain, std::uint64_t seed) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(particles);
  s.mutable_scene()->set_seed(seed);
  s.mutable_triaxial()->set_confining_pa(20e3);
  s.mutable_triaxial()->set_max_axial_strain(max_strain);
  return s;
}

grpc::Status try_submit(const Daemon& d, const v1::ExperimentSpec& spec, std::string* id) {
  v1::SubmitExperimentRequest req;
  *req.mutable_spec() = spec;
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  if (id) *id = resp.id();
  return st;
}

std::string submit(const Daemon& d, const v1::ExperimentSpec& spec) {
  std::string id;
  auto st = try_submit(d, spec, &id);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return id;
}

// Follows WatchJob until `until` says stop or the job ends; returns the last state seen.
std::string watch(const Daemon& d, const std::string& id,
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
    if (until && until(p)) {
      c.TryCancel();
      break;
    }
  }
  reader->Finish();
  return state;
}

grpc::Status get_job(const Daemon& d, const std::string& id, v1::Job* j) {
  v1::GetJobRequest req;
  req.set_id(id);
  auto c = ctx();
  return stub(d)->GetJob(c.get(), req, j);
}

grpc::Status get_results(const Daemon& d, const std::string& id, v1::GetResultsResponse* r) {
  v1::GetResultsRequest req;
  req.set_id(id);
  req.set_page_size(100000);
  auto c = ctx();
  return stub(d)->GetResults(c.get(), req, r);
}

std::string results_bytes(const Daemon& d, const std::string& id) {
  v1::GetResultsResponse r;
  auto st = get_results(d, id, &r);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return r.SerializeAsString();
}

std::string make_dir(const char* tag) {
  std::string t = std::string("/tmp/pendular-") + tag + "-XXXXXX";
  std::vector<char> buf(t.begin(), t.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
  return buf.data();
}

// pendulard on `dir` that is expected to refuse: its exit code and stderr.
// Bounded: a daemon that starts instead is stopped after 60 s (exit 124).
pendular::testing::RunResult start_refused(const std::string& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {"/usr/bin/timeout", "60", pendulard_path(), "--listen", "127.0.0.1:0",
                                   "--data-dir", dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run(argv);
}

// A data dir holding two succeeded jobs, stopped cleanly, and a backup of it.
struct Populated {
  std::string dir, backup;
  std::vector<std::string> ids;
  std::vector<std::string> results;  // GetResults bytes, per id
};

Populated populate(const char* tag) {
  Populated p;
  p.dir = make_dir(tag);
  Daemon d({"--workers", "1"}, p.dir);
  for (std::uint64_t seed : {1, 2}) {
    p.ids.push_back(submit(d, small_triaxial(120, 0.05, seed)));
    EXPECT_EQ(watch(d, p.ids.back()), "succeeded");
    p.results.push_back(results_bytes(d, p.ids.back()));
  }
  p.backup = p.dir + "-backup.db";
  auto b = run({pendular_path(), "--server", d.address(), "-o", "json", "backup", p.backup});
  EXPECT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.out.find("\"store_id\""), std::string::npos) << b.out;
  EXPECT_EQ(d.stop(SIGTERM, 10), 0);
  return p;
}

void remove_populated(const Populated& p) {
  std::error_code ec;
  fs::remove_all(p.dir, ec);
  fs::remove(p.backup, ec);
}

TEST(StoreFaults, EmptiedOrDeletedDatabaseRefusesToStartAndABackupRestoresEverything) {
  for (const bool delete_file : {false, true}) {
    Populated p = populate("lostdb");
    if (delete_file)
      fs::remove(p.dir + "/pendular.db");
    else
      fs::resize_file(p.dir + "/pendular.db", 0);
    auto r = start_refused(p.dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("refusing to start"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(delete_file ? "is missing" : "is empty (0 bytes)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--restore FILE"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--init"), std::string::npos) << r.err;
    // Refusing changed nothing: it refuses again.
    EXPECT_EQ(start_refused(p.dir).exit_code, 1);
    {
      Daemon d({"--restore", p.backup}, p.dir);
      for (std::size_t k = 0; k < p.ids.size(); ++k)
        EXPECT_EQ(results_bytes(d, p.ids[k]), p.results[k]) << "restored results identical";
      EXPECT_NE(d.stderr_text().find("restored store"), std::string::npos);
    }
    bool kept = false;
    for (const auto& e : fs::directory_iterator(p.dir))
      kept = kept || e.path().filename().string().rfind("replaced-", 0) == 0;
    EXPECT_TRUE(kept) << "the files the restore replaced are kept";
    // And it starts normally afterwards.
    {
      Daemon d({}, p.dir);
      v1::Job j;
      EXPECT_TRUE(get_job(d, p.ids[0], &j).ok());
    }
    remove_populated(p);
  }
}

TEST(StoreFaults, InitStartsAnEmptyStoreAndKeepsTheOldFiles) {
  Populated p = populate("init");
  fs::resize_file(p.dir + "/pendular.db", 0);
  ASSERT_EQ(start_refused(p.dir).exit_code, 1);
  {
    Daemon d({"--init"}, p.dir);
    v1::Job j;
    EXPECT_EQ(get_job(d, p.ids[0], &j).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  bool kept = false;
  for (const auto& e : fs::directory_iterator(p.dir))
    kept = kept || (e.path().filename().string().rfind("lost-", 0) == 0 && fs::exists(e.path() / "store.state"));
  EXPECT_TRUE(kept);
  remove_populated(p);
}

TEST(StoreFaults, DeletedWalAfterKillNineRefusesToStart) {
  const std::string dir = make_dir("wal");
  std::string id;
  {
    Daemon d({"--workers", "1"}, dir);
    id = submit(d, small_triaxial(120, 0.02, 1));
    ASSERT_EQ(watch(d, id), "succeeded");
    ASSERT_EQ(d.stop(SIGKILL, 10), -SIGKILL);
  }
  ASSERT_TRUE(fs::exists(dir + "/pendular.db-wal")) << "a killed daemon leaves its WAL";
  ASSERT_GT(fs::file_size(dir + "/pendular.db-wal"), 0u);
  fs::remove(dir + "/pendular.db-wal");
  fs::remove(dir + "/pendular.db-shm");
  auto r = start_refused(dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("did not stop cleanly"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("write-ahead log"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("certainly lost"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--recover"), std::string::npos) << r.err;
  EXPECT_EQ(start_refused(dir).exit_code, 1) << "still refused: nothing was changed";
  {
    // --recover accepts what the database holds, and says so.
    Daemon d({"--recover"}, dir);
    EXPECT_NE(d.stderr_text().find("--recover"), std::string::npos);
    v1::Job j;
    const auto st = get_job(d, id, &j);
    EXPECT_TRUE(st.ok() || st.error_code() == grpc::StatusCode::NOT_FOUND) << st.error_message();
  }
  fs::remove_all(dir);
}

// Bytes corrupted inside the database: a result row's bytes (SQLite cannot
// see it; the row checksum does), then a stretch of pages (SQLite sees it).
TEST(StoreFaults, CorruptedBytesAreDataLossNamingTheJobNeverPartialRows) {
  Populated p = populate("corrupt");
  const std::string db = p.dir + "/pendular.db";
  std::string file;
  {
    std::ifstream in(db, std::ios::binary);
    file.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // One series row of the first job, located by its bytes.
  v1::GetResultsResponse first;
  ASSERT_TRUE(first.ParseFromString(p.results[0]));
  ASSERT_GT(first.series_size(), 30);
  const std::string row = first.series(30).SerializeAsString();
  const auto at = file.find(row);
  ASSERT_NE(at, std::string::npos) << "the row's bytes are in the file";
  {
    std::fstream f(db, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(at + row.size() / 2));
    const char flipped = static_cast<char>(file[at + row.size() / 2] ^ 0x5a);
    f.write(&flipped, 1);
  }
  {
    Daemon d({}, p.dir);  // quick_check cannot see a changed payload byte
    v1::GetResultsResponse r;
    auto st = get_results(d, p.ids[0], &r);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::DATA_LOSS) << st.error_message();
    EXPECT_NE(st.error_message().find(p.ids[0]), std::string::npos) << st.error_message();
    EXPECT_EQ(r.series_size(), 0) << "no partial rows beside the error";
    EXPECT_EQ(results_bytes(d, p.ids[1]), p.results[1]) << "the other job is intact";
    ASSERT_EQ(d.stop(SIGTERM, 10), 0);
    EXPECT_NE(d.stderr_text().find("DATA LOSS"), std::string::npos) << "logged";
  }
  // Random bytes over a stretch of pages in the file's middle.
  {
    std::mt19937 rng(7);
    std::fstream f(db, std::ios::binary | std::ios::in | std::ios::out);
    const auto size = fs::file_size(db);
    f.seekp(static_cast<std::streamoff>(size / 2));
    for (int k = 0; k < 8192; ++k) f.put(static_cast<char>(rng()));
  }
  auto refused = start_refused(p.dir);
  if (refused.exit_code == 1 && refused.err.find("refusing to start") != std::string::npos) {
    EXPECT_NE(refused.err.find("--recover"), std::string::npos) << refused.err;
  } else {
    ADD_FAILURE() << "a stretch of random pages should fail quick_check: " << refused.err;
  }
  // --recover: whatever survives is served whole, the rest is DATA_LOSS, failed or gone; never partial.
  {
    Daemon d({"--recover"}, p.dir);
    for (std::size_t k = 0; k < p.ids.size(); ++k) {
      v1::Job j;
      auto js = get_job(d, p.ids[k], &j);
      ASSERT_TRUE(js.ok() || js.error_code() == grpc::StatusCode::NOT_FOUND ||
                  js.error_code() == grpc::StatusCode::DATA_LOSS)
          << js.error_code() << " " << js.error_message();
      if (!js.ok() || j.state() != "succeeded") continue;
      v1::GetResultsResponse r;
      auto st = get_results(d, p.ids[k], &r);
      ASSERT_TRUE(st.ok()) << st.error_message();
      EXPECT_EQ(r.SerializeAsString(), p.results[k]) << "a succeeded job's results are complete and unchanged";
    }
  }
  remove_populated(p);
}

// A small tmpfs as the data directory, filled up on purpose.
class DiskFull : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_dir("full");
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=16m") != 0) {
      const std::string why = std::strerror(errno);
      fs::remove_all(dir_);
      dir_.clear();
      GTEST_SKIP() << "cannot mount a tmpfs for the disk-full tests (" << why << "); they need root";
    }
  }
  void TearDown() override {
    if (dir_.empty()) return;
    ::umount2(dir_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
  }
  // Writes a file until the file system is full.
  void fill() {
    std::ofstream f(dir_ + "/filler", std::ios::binary | std::ios::app);
    const std::string block(64 * 1024, '\0');
    for (int k = 0; k < 4096 && f; ++k) f.write(block.data(), static_cast<std::streamsize>(block.size())), f.flush();
    // Top off the last few bytes too.
    std::ofstream g(dir_ + "/filler2", std::ios::binary);
    for (int k = 0; k < 65536 && g; ++k) g.put('\0'), g.flush();
  }
  void unfill() {
    fs::remove(dir_ + "/filler");
    fs::remove(dir_ + "/filler2");
  }
  std::string dir_;
};

TEST_F(DiskFull, DuringARunTheJobFailsSayingSoAndTheDaemonKeepsServing) {
  Daemon d({"--workers", "1"}, dir_);
  const std::string done = submit(d, small_triaxial(120, 0.02, 1));
  ASSERT_EQ(watch(d, done), "succeeded");
  const std::string kept = results_bytes(d, done);
  const std::string id = submit(d, small_triaxial(400, 0.05, 2));
  watch(d, id, [](const v1::JobProgress& p) { return p.state() == "running" && p.step() > 0; });
  fill();
  // The job ends, or its end waits for room; either way the daemon answers meanwhile.
  for (int k = 0; k < 600; ++k) {
    v1::Job j;
    ASSERT_TRUE(get_job(d, id, &j).ok());
    if (j.state() != "running") break;
    // Its results' own disk-full error (a warning that its prepared sample was not stored comes first).
    if (d.stderr_text().find("disk full: " + dir_ + ": its results") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  auto health = run({pendular_path(), "--server", d.address(), "health"});
  EXPECT_EQ(health.exit_code, 0) << "still serving on a full disk: " << health.err;
  unfill();
  EXPECT_EQ(watch(d, id), "failed");
  v1::Job j;
  ASSERT_TRUE(get_job(d, id, &j).ok());
  EXPECT_NE(j.error().find("disk full: " + dir_), std::string::npos) << j.error();
  EXPECT_EQ(results_bytes(d, done), kept) << "what was stored before is untouched";
  // With room again, jobs run and store their results.
  const std::string again = submit(d, small_triaxial(120, 0.02, 3));
  EXPECT_EQ(watch(d, again), "succeeded");
  EXPECT_EQ(d.stop(SIGTERM, 10), 0) << "never aborted";
}

TEST_F(DiskFull, OnSubmitItIsResourceExhaustedNamingTheDataDir) {
  Daemon d({"--workers", "1"}, dir_);
  const std::string done = submit(d, small_triaxial(120, 0.02, 1));
  ASSERT_EQ(watch(d, done), "succeeded");
  const std::string kept = results_bytes(d, done);
  fill();
  grpc::Status refused;
  int accepted = 0;
  for (int k = 0; k < 300 && refused.ok(); ++k) {
    std::string id;
    refused = try_submit(d, small_triaxial(120, 0.02, 100 + static_cast<std::uint64_t>(k)), &id);
    if (refused.ok()) ++accepted;
  }
  ASSERT_FALSE(refused.ok()) << accepted << " submits fit on a full disk";
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
  EXPECT_NE(refused.error_message().find("disk full: " + dir_), std::string::npos) << refused.error_message();
  auto cli = run({pendular_path(), "--server", d.address(), "submit", "triaxial", "--particles", "120"});
  EXPECT_EQ(cli.exit_code, 2) << cli.err;
  EXPECT_NE(cli.err.find("disk full"), std::string::npos) << cli.err;
  EXPECT_EQ(results_bytes(d, done), kept);
  unfill();
  std::string id;
  EXPECT_TRUE(try_submit(d, small_triaxial(120, 0.02, 999), &id).ok()) << "room again, submits work";
  EXPECT_EQ(d.stop(SIGTERM, 30), 0);
}

}  // namespace
