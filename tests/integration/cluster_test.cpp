// pendulard --executor slurm against a real single-node Slurm (deploy/slurm-local.sh, started by
// the ctest fixture slurm_cluster): a campaign runs as Slurm jobs under our ids and lands exactly
// once; cancel reaches Slurm; kill -9 and restart neither loses nor doubles a job; a job whose
// step is killed is requeued by Slurm and still completes once, as one job. Jobs of seconds each.
#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "pendular/v1/experiments.grpc.pb.h"
#include "pendular/v1/runner.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::run;
namespace v1 = pendular::v1;
using Clock = std::chrono::steady_clock;

std::string sh(const std::string& cmd, int* code = nullptr) {
  auto r = run({"/bin/sh", "-c", cmd});
  if (code) *code = r.exit_code;
  return r.out + r.err;
}

struct SlurmJob {
  std::string id, name, state;
  int restarts = 0;
};

// Every job squeue --json lists (finished ones stay for MinJobAge, 300 s here).
std::vector<SlurmJob> squeue() {
  auto r = run({"/bin/sh", "-c", "squeue --json"});
  std::vector<SlurmJob> out;
  const auto doc = nlohmann::json::parse(r.out, nullptr, false);
  if (doc.is_discarded()) return out;
  for (const auto& j : doc["jobs"]) {
    SlurmJob s;
    s.id = std::to_string(j.value("job_id", 0LL));
    s.name = j.value("name", std::string());
    const auto& st = j["job_state"];
    s.state = st.is_string() ? st.get<std::string>() : (st.is_array() && !st.empty() ? st[0].get<std::string>() : "");
    s.restarts = j.value("restart_cnt", 0);
    out.push_back(s);
  }
  return out;
}

std::vector<SlurmJob> slurm_jobs_named(const std::string& job_id) {
  std::vector<SlurmJob> out;
  for (auto& j : squeue())
    if (j.name == "pendular-" + job_id) out.push_back(j);
  return out;
}

bool wait_for(const std::function<bool()>& ok, double seconds) {
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
  while (Clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return ok();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

class Cluster : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* conf = std::getenv("SLURM_CONF");
    if (!conf || !*conf) ::setenv("SLURM_CONF", "/tmp/pendular-slurm/slurm.conf", 1);
    int code = 0;
    const std::string status = sh(pendular::testing::source_dir() + "/deploy/slurm-local.sh status", &code);
    if (code != 0) {
      std::string log;
      if (const char* p = std::getenv("PENDULAR_SLURM_START_LOG")) {
        std::ifstream f(p);
        std::stringstream s;
        s << f.rdbuf();
        log = s.str();
      }
      GTEST_SKIP() << "the local Slurm cluster is not running (deploy/slurm-local.sh start said: "
                   << (log.empty() ? status : log) << ")";
    }
  }

  static std::vector<std::string> slurm_args() { return {"--executor", "slurm", "--slurm-poll-ms", "300"}; }

  static std::unique_ptr<v1::ExperimentService::Stub> stub(const Daemon& d) {
    return v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
  }
  static std::unique_ptr<grpc::ClientContext> ctx() {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    return c;
  }
  static v1::Job job(const Daemon& d, const std::string& id) {
    v1::GetJobRequest req;
    req.set_id(id);
    v1::Job j;
    auto c = ctx();
    EXPECT_TRUE(stub(d)->GetJob(c.get(), req, &j).ok());
    return j;
  }
  static std::string submit(const Daemon& d, int particles, double strain, std::uint64_t seed = 1) {
    v1::SubmitExperimentRequest req;
    auto* s = req.mutable_spec();
    s->mutable_scene()->set_particles(particles);
    s->mutable_scene()->set_seed(seed);
    s->mutable_triaxial()->set_max_axial_strain(strain);
    v1::SubmitExperimentResponse resp;
    auto c = ctx();
    auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp.id();
  }
  static v1::SubmitCampaignResponse campaign(const Daemon& d, int particles, double strain, int seeds) {
    v1::SubmitCampaignRequest req;
    auto* c = req.mutable_campaign();
    c->mutable_base()->mutable_scene()->set_particles(particles);
    c->mutable_base()->mutable_triaxial()->set_max_axial_strain(strain);
    c->add_confining_pa(10e3);
    c->add_confining_pa(20e3);
    for (int s = 1; s <= seeds; ++s) c->add_seeds(static_cast<std::uint64_t>(s));
    v1::SubmitCampaignResponse resp;
    auto cc = ctx();
    auto st = stub(d)->SubmitCampaign(cc.get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp;
  }
  static bool all_in(const Daemon& d, const std::vector<std::string>& ids, const std::string& state) {
    for (const auto& id : ids)
      if (job(d, id).state() != state) return false;
    return true;
  }
  static v1::GetResultsResponse results(const Daemon& d, const std::string& id) {
    v1::GetResultsRequest req;
    req.set_id(id);
    req.set_page_size(100000);
    v1::GetResultsResponse r;
    auto c = ctx();
    EXPECT_TRUE(stub(d)->GetResults(c.get(), req, &r).ok());
    return r;
  }
  // The result file the node wrote for a job, as the daemon's executor reads it.
  static v1::RunOutput result_file(const std::string& data_dir, const std::string& id) {
    std::ifstream f(data_dir + "/slurm/" + id + "/result.pb", std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    v1::RunOutputFile file;
    v1::RunOutput out;
    EXPECT_TRUE(file.ParseFromString(s.str()) && out.ParseFromString(file.payload())) << id;
    return out;
  }
};

TEST_F(Cluster, CampaignRunsAsSlurmJobsUnderOurIdsAndLandsExactlyOnce) {
  Daemon d(slurm_args());
  const auto camp = campaign(d, 200, 0.02, 2);  // 2 sigma3 x 2 seeds: four jobs of about a second
  ASSERT_EQ(camp.job_ids_size(), 4);
  const std::vector<std::string> ids(camp.job_ids().begin(), camp.job_ids().end());
  ASSERT_TRUE(wait_for([&] { return all_in(d, ids, "succeeded"); }, 180)) << d.stderr_text();
  std::set<std::string> slurm_ids;
  for (const auto& id : ids) {
    const v1::Job j = job(d, id);
    EXPECT_EQ(j.executor(), "slurm");
    EXPECT_EQ(j.attempts(), 1);
    ASSERT_FALSE(j.slurm_job_id().empty()) << id;
    slurm_ids.insert(j.slurm_job_id());
    // Visible to Slurm under our job id, once, with the id we stored.
    const auto named = slurm_jobs_named(id);
    ASSERT_EQ(named.size(), 1u) << id;
    EXPECT_EQ(named[0].id, j.slurm_job_id());
    EXPECT_EQ(named[0].state, "COMPLETED");
    // What the node wrote is what the store serves.
    const v1::RunOutput file = result_file(d.data_dir(), id);
    const v1::GetResultsResponse r = results(d, id);
    EXPECT_EQ(r.summary().SerializeAsString(), file.summary().SerializeAsString());
    ASSERT_EQ(r.series_size(), file.series_size());
    EXPECT_GT(r.series_size(), 5);
    EXPECT_EQ(count(d.stderr_text(), "job " + id + " succeeded on Slurm"), 1) << "ingested exactly once";
  }
  EXPECT_EQ(slurm_ids.size(), 4u);
  // The campaign summary works on Slurm results as on local ones.
  auto summary = run({pendular_path(), "--server", d.address(), "summary", camp.campaign_id()});
  EXPECT_EQ(summary.exit_code, 0) << summary.err;
  EXPECT_NE(summary.out.find("4 of 4 jobs succeeded"), std::string::npos) << summary.out;
}

TEST_F(Cluster, WatchFollowsASlurmJobFromItsProgressFile) {
  Daemon d(slurm_args());
  const std::string id = submit(d, 500, 0.2);  // about ten seconds of work: several progress files
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  v1::WatchJobRequest req;
  req.set_id(id);
  auto reader = stub(d)->WatchJob(&c, req);
  v1::JobProgress p;
  int live = 0;
  double last = 0;
  std::string state;
  while (reader->Read(&p)) {
    state = p.state();
    if (p.state() == "running" && p.fraction() > 0) {
      ++live;
      EXPECT_GE(p.fraction(), last) << "never backwards";
      last = p.fraction();
      EXPECT_FALSE(p.phase().empty());
    }
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(state, "succeeded");
  EXPECT_GE(live, 2) << "progress from the node's progress file reached the watcher";
}

// outputs.vtk_interval on Slurm: the node writes the records into the job's work directory and
// lists them in its result file; the daemon checks them, moves them into DATA_DIR/vtk/JOB with
// their manifest, and `pendular results --vtk` fetches them as a local worker's.
TEST_F(Cluster, VtkRecordsOfASlurmJobAreTakenInAndFetched) {
  Daemon d(slurm_args());
  v1::SubmitExperimentRequest req;
  auto* s = req.mutable_spec();
  s->mutable_scene()->set_particles(120);
  s->mutable_triaxial()->set_max_axial_strain(0.01);
  s->mutable_outputs()->set_vtk_interval(0.005);
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const std::string id = resp.id();
  ASSERT_TRUE(wait_for([&] { return job(d, id).state() == "succeeded" || job(d, id).state() == "failed"; }, 300));
  ASSERT_EQ(job(d, id).state(), "succeeded") << job(d, id).error();
  EXPECT_EQ(result_file(d.data_dir(), id).vtk_files_size(), 4 * 4 + 4) << "4 records of 4 files, and 4 .pvd";
  EXPECT_FALSE(std::filesystem::exists(d.data_dir() + "/slurm/" + id + "/vtk")) << "moved, not copied";
  EXPECT_TRUE(std::filesystem::exists(d.data_dir() + "/vtk/" + id + "/manifest.pb"));
  const std::string out = d.data_dir() + "/fetched";
  auto r = run({pendular_path(), "--server", d.address(), "results", id, "--vtk", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream pvd(out + "/particles.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  EXPECT_EQ(count(text.str(), "<DataSet "), 4) << text.str();
  EXPECT_TRUE(std::filesystem::exists(out + "/menisci_0003.vtu"));
}

TEST_F(Cluster, CancelReachesSlurm) {
  Daemon d(slurm_args());
  const std::string id = submit(d, 2000, 0.2);  // minutes of work: cancelled long before the end
  ASSERT_TRUE(wait_for([&] {
    auto n = slurm_jobs_named(id);
    return !n.empty() && n[0].state == "RUNNING";
  }, 60)) << d.stderr_text();
  const std::string sid = job(d, id).slurm_job_id();
  auto c = run({pendular_path(), "--server", d.address(), "cancel", id});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  ASSERT_TRUE(wait_for([&] { return job(d, id).state() == "cancelled"; }, 60)) << d.stderr_text();
  EXPECT_NE(sh("scontrol show job -o " + sid).find("JobState=CANCELLED"), std::string::npos);
  EXPECT_NE(d.stderr_text().find("scancel " + sid), std::string::npos);
  // Nothing of it runs on: no pendular-run for this job is left.
  EXPECT_TRUE(wait_for([&] { return sh("pgrep -f 'job --job-id .?" + id + "' || true").empty(); }, 30));
}

TEST_F(Cluster, KillNineAndRestartNeitherLosesNorDoublesAJob) {
  char tmpl[] = "/tmp/pendular-cluster-XXXXXX";
  ASSERT_TRUE(::mkdtemp(tmpl));
  const std::string dir = tmpl;
  std::vector<std::string> ids;
  {
    Daemon a(slurm_args(), dir);
    const auto camp = campaign(a, 400, 0.04, 3);  // six jobs of a few seconds
    ids.assign(camp.job_ids().begin(), camp.job_ids().end());
    ASSERT_TRUE(wait_for([&] {
      for (const auto& id : ids)
        if (!slurm_jobs_named(id).empty()) return true;
      return false;
    }, 60));
    EXPECT_EQ(a.stop(SIGKILL, 10), -SIGKILL);
  }
  // As if the daemon had died between sbatch and storing the Slurm id: the restart must find the
  // job by its name, not submit it again. (Raw SQLite, keeping the WAL a killed daemon leaves.)
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir + "/pendular.db").c_str(), &db), SQLITE_OK);
    int persist = 1;
    sqlite3_file_control(db, "main", SQLITE_FCNTL_PERSIST_WAL, &persist);
    ASSERT_EQ(sqlite3_exec(db,
                           "UPDATE jobs SET slurm_job_id = '' WHERE seq = (SELECT MIN(seq) FROM jobs WHERE "
                           "state = 'running' AND slurm_job_id != '')",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // jobs go on finishing with no daemon
  Daemon b(slurm_args(), dir);
  ASSERT_TRUE(wait_for([&] { return all_in(b, ids, "succeeded"); }, 240)) << b.stderr_text();
  const std::string log = b.stderr_text();  // both daemons' stderr: the same file, appended
  for (const auto& id : ids) {
    EXPECT_EQ(slurm_jobs_named(id).size(), 1u) << id << ": submitted once";
    EXPECT_EQ(count(log, "job " + id + " succeeded on Slurm"), 1) << id << ": ingested once";
    EXPECT_EQ(job(b, id).attempts(), 1) << id;
    EXPECT_EQ(results(b, id).series_size(), result_file(dir, id).series_size()) << id;
  }
  EXPECT_NE(log.find("found Slurm job"), std::string::npos) << "the job without a stored Slurm id was found by name";
  EXPECT_EQ(b.stop(SIGTERM, 30), 0);
  std::filesystem::remove_all(dir);
}

// Kills the job's batch step (slurmstepd and what it runs) and slurmd, as a node failure would, then
// starts slurmd again: at its registration slurmctld finds the batch job missing and requeues it
// (--requeue), to run again after cred_expire (30 s here). slurmctld only declares a batch job
// missing once both its start and its last report from the node are older than BatchStartTimeout
// plus MessageTimeout (10 + 10 s by default): slurmd comes back 25 s after the kill.
void kill_step(const std::string& slurm_id, const std::string& job_id) {
  sh("for p in $(pgrep -f 'slurmstepd: \\[" + slurm_id + "\\.batch\\]'); do kill -9 $p; done; "
     "for p in $(pgrep -f 'job --job-id .?" + job_id + "'); do kill -9 $p; done; "
     "kill -9 $(cat /tmp/pendular-slurm/slurmd.pid) 2>/dev/null; sleep 25; slurmd");
}

TEST_F(Cluster, AJobWhoseStepIsKilledIsRequeuedBySlurmAndCompletesOnce) {
  Daemon d(slurm_args());
  const std::string id = submit(d, 400, 0.06);
  ASSERT_TRUE(wait_for([&] {
    return std::filesystem::exists(d.data_dir() + "/slurm/" + id + "/progress.pb");
  }, 60)) << "the run started: " << d.stderr_text();
  const std::string sid = job(d, id).slurm_job_id();
  ASSERT_FALSE(sid.empty());
  kill_step(sid, id);
  ASSERT_TRUE(wait_for([&] { return job(d, id).state() == "succeeded"; }, 200)) << d.stderr_text();
  const v1::Job j = job(d, id);
  EXPECT_EQ(j.attempts(), 2) << "one job here, two runs on Slurm";
  EXPECT_EQ(j.slurm_job_id(), sid) << "Slurm requeues under the same id";
  const auto named = slurm_jobs_named(id);
  ASSERT_EQ(named.size(), 1u);
  EXPECT_EQ(named[0].restarts, 1);
  EXPECT_EQ(result_file(d.data_dir(), id).attempt(), 1) << "the result is the second run's (SLURM_RESTART_COUNT=1)";
  EXPECT_EQ(count(d.stderr_text(), "job " + id + " succeeded on Slurm"), 1);
  EXPECT_NE(d.stderr_text().find("Slurm requeued job " + sid), std::string::npos);
}

TEST_F(Cluster, AJobSbatchRefusesFailsWithSlurmsWords) {
  // A partition that exists at start and is gone when the job is submitted.
  sh("scontrol delete PartitionName=pendular_gone 2>/dev/null; scontrol create PartitionName=pendular_gone Nodes=ALL");
  auto args = slurm_args();
  args.insert(args.end(), {"--slurm-partition", "pendular_gone"});
  Daemon d(args);
  sh("scontrol delete PartitionName=pendular_gone");
  const std::string id = submit(d, 200, 0.02);
  ASSERT_TRUE(wait_for([&] { return job(d, id).state() == "failed"; }, 60));
  EXPECT_NE(job(d, id).error().find("sbatch refused the job"), std::string::npos) << job(d, id).error();
  EXPECT_NE(job(d, id).error().find("artition"), std::string::npos) << "sbatch's own words: " << job(d, id).error();
}

TEST_F(Cluster, ABadPartitionOrTimeLimitIsRefusedAtStart) {
  const std::string dir = "/tmp/pendular-preflight-p" + std::to_string(::getpid());
  auto p = run({pendular::testing::pendulard_path(), "--listen", "127.0.0.1:0", "--data-dir", dir, "--executor",
                "slurm", "--slurm-partition", "nosuchpartition"});
  EXPECT_EQ(p.exit_code, 2) << p.err;
  EXPECT_EQ(std::count(p.err.begin(), p.err.end(), '\n'), 1) << p.err;
  EXPECT_NE(p.err.find("--slurm-partition nosuchpartition is not a partition of this cluster (sinfo lists: debug"),
            std::string::npos)
      << p.err;
  auto t = run({pendular::testing::pendulard_path(), "--listen", "127.0.0.1:0", "--data-dir", dir, "--executor",
                "slurm", "--slurm-time", "ten minutes"});
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_NE(t.err.find("--slurm-time must be an sbatch time limit"), std::string::npos) << t.err;
  std::filesystem::remove_all(dir);
}

TEST(ClusterPreflight, NoSlurmIsRefusedAtStartWithOneLine) {
  auto r = run({pendular::testing::pendulard_path(), "--listen", "127.0.0.1:0", "--data-dir",
                "/tmp/pendular-preflight-" + std::to_string(::getpid()), "--executor", "slurm"},
               {"SLURM_CONF=/nonexistent/slurm.conf"});
  std::filesystem::remove_all("/tmp/pendular-preflight-" + std::to_string(::getpid()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--executor slurm: Slurm does not answer"), std::string::npos) << r.err;
}

}  // namespace
