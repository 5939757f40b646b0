// Limits that hold, against a real pendulard: campaign sizes checked before
// anything is expanded, the queue limit under 50 concurrent submitters, the
// attempts cap for a job that keeps killing the daemon, the WatchJob cap
// (streams without a thread each), bounded echoes and empty ids.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "pendular/v1/experiments.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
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

v1::ExperimentSpec triaxial(int particles, double max_strain, std::uint64_t seed = 1) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(particles);
  s.mutable_scene()->set_seed(seed);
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

// Waits (through WatchJob, no sleeping) until the job runs and has stepped.
void wait_running(const Daemon& d, const std::string& id) {
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  v1::WatchJobRequest req;
  req.set_id(id);
  auto reader = stub(d)->WatchJob(&c, req);
  v1::JobProgress p;
  while (reader->Read(&p))
    if (p.state() == "running" && p.step() > 0) {
      c.TryCancel();
      break;
    }
  reader->Finish();
}

v1::Job get_job(const Daemon& d, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job j;
  auto c = ctx();
  auto st = stub(d)->GetJob(c.get(), req, &j);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return j;
}

int list_count(const Daemon& d, const std::string& state) {
  v1::ListJobsRequest req;
  req.set_state(state);
  req.set_page_size(1000);
  v1::ListJobsResponse resp;
  auto c = ctx();
  EXPECT_TRUE(stub(d)->ListJobs(c.get(), req, &resp).ok());
  return resp.jobs_size();
}

int daemon_threads(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

TEST(Limits, CampaignSizesAreCheckedBeforeAnythingIsExpanded) {
  Daemon d;
  auto campaign = [&](int per_axis) {
    v1::SubmitCampaignRequest req;
    auto* c = req.mutable_campaign();
    *c->mutable_base() = triaxial(100, 0.01);
    for (int k = 0; k < per_axis; ++k) {
      c->add_theta_deg(k % 90);
      c->add_suctions_pa(0);
      c->add_confining_pa(10e3 + k);
      c->add_seeds(static_cast<std::uint64_t>(k + 1));
    }
    v1::SubmitCampaignResponse resp;
    auto cc = ctx();
    return stub(d)->SubmitCampaign(cc.get(), req, &resp);
  };
  // 65,536 values each: 2^64 jobs, which wraps a 64-bit product to 0.
  auto huge = campaign(65536);
  EXPECT_EQ(huge.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << huge.error_message();
  EXPECT_NE(huge.error_message().find("campaign.theta_deg holds 65536 values; at most 1000"), std::string::npos)
      << huge.error_message();
  // Within each axis's bound, the product is checked against the queue limit without overflow.
  auto big = campaign(1000);
  EXPECT_EQ(big.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << big.error_message();
  EXPECT_NE(big.error_message().find("1000 x 1000 x 1000 x 1000"), std::string::npos) << big.error_message();
  EXPECT_NE(big.error_message().find("--max-queued-jobs"), std::string::npos) << big.error_message();
  auto over = campaign(6);  // 1296 > 1000
  EXPECT_EQ(over.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << over.error_message();
  EXPECT_EQ(list_count(d, ""), 0) << "nothing was queued";
}

TEST(Limits, FiftyConcurrentSubmittersNeverPassTheQueueLimit) {
  constexpr int kLimit = 10, kClients = 50;
  Daemon d({"--workers", "1", "--max-queued-jobs", std::to_string(kLimit)});
  // The one worker is kept busy, so every accepted job stays queued.
  const std::string busy = submit(d, triaxial(3000, 0.2));
  wait_running(d, busy);
  std::atomic<int> ok{0}, full{0}, other{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i)
    clients.emplace_back([&, i] {
      auto s = stub(d);
      v1::SubmitExperimentRequest req;
      *req.mutable_spec() = triaxial(100, 0.01, static_cast<std::uint64_t>(i + 1));
      req.set_idempotency_key("racer-" + std::to_string(i));
      v1::SubmitExperimentResponse resp;
      while (!go.load()) std::this_thread::yield();
      auto c = ctx();
      auto st = s->SubmitExperiment(c.get(), req, &resp);
      if (st.ok())
        ++ok;
      else if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED &&
               st.error_message().find("--max-queued-jobs") != std::string::npos)
        ++full;
      else
        ++other;
    });
  go = true;
  for (auto& t : clients) t.join();
  EXPECT_EQ(ok.load(), kLimit);
  EXPECT_EQ(full.load(), kClients - kLimit);
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(list_count(d, "queued"), kLimit);
}

TEST(Limits, AJobThatKeepsKillingTheDaemonEndsFailedAfterMaxAttempts) {
  const std::string dir = fs::temp_directory_path() / ("pendular-attempts-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string id;
  for (int kill = 1; kill <= 3; ++kill) {
    Daemon d({"--workers", "1", "--max-attempts", "3"}, dir);
    if (kill == 1) id = submit(d, triaxial(2000, 0.2));
    wait_running(d, id);
    EXPECT_EQ(get_job(d, id).attempts(), kill);
    ASSERT_EQ(d.stop(SIGKILL, 10), -SIGKILL);
  }
  {
    Daemon d({"--workers", "1", "--max-attempts", "3"}, dir);
    const v1::Job j = get_job(d, id);
    EXPECT_EQ(j.state(), "failed");
    EXPECT_EQ(j.attempts(), 3) << "not started a fourth time";
    EXPECT_NE(j.error().find("crashed 3 times"), std::string::npos) << j.error();
    EXPECT_NE(j.error().find("--max-attempts"), std::string::npos) << j.error();
    ASSERT_EQ(d.stop(SIGTERM, 10), 0);
    EXPECT_NE(d.stderr_text().find("not retried"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Limits, WatchStreamsAreCappedAndHoldNoThreadEach) {
  constexpr int kMax = 60;
  Daemon d({"--workers", "1", "--max-watchers", std::to_string(kMax)});
  const std::string id = submit(d, triaxial(3000, 0.2));
  wait_running(d, id);
  const int before = daemon_threads(d.pid());
  struct Stream {
    grpc::ClientContext c;
    std::unique_ptr<grpc::ClientReader<v1::JobProgress>> r;
  };
  auto s = stub(d);
  std::vector<std::unique_ptr<Stream>> open;
  v1::WatchJobRequest req;
  req.set_id(id);
  for (int k = 0; k < kMax; ++k) {
    auto st = std::make_unique<Stream>();
    st->r = s->WatchJob(&st->c, req);
    v1::JobProgress p;
    ASSERT_TRUE(st->r->Read(&p)) << "stream " << k;  // registered and served
    open.push_back(std::move(st));
  }
  const int during = daemon_threads(d.pid());
  std::printf("daemon threads: %d with no stream, %d with %d WatchJob streams open\n", before, during, kMax);
  RecordProperty("threads_before", before);
  RecordProperty("threads_with_streams", during);
  EXPECT_LT(during - before, kMax / 3) << before << " threads before, " << during << " with " << kMax << " streams";
  // One past the cap.
  {
    grpc::ClientContext c;
    auto r = s->WatchJob(&c, req);
    v1::JobProgress p;
    EXPECT_FALSE(r->Read(&p));
    auto st = r->Finish();
    EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
    EXPECT_NE(st.error_message().find("--max-watchers " + std::to_string(kMax)), std::string::npos)
        << st.error_message();
  }
  // Every open stream still gets updates.
  for (auto& st : open) {
    v1::JobProgress p;
    EXPECT_TRUE(st->r->Read(&p));
    EXPECT_EQ(p.id(), id);
  }
  for (auto& st : open) {
    st->c.TryCancel();
    st->r->Finish();
  }
  EXPECT_EQ(d.stop(SIGTERM, 10), 0);
}

TEST(Limits, EmptyIdsAreInvalidAndLongOnesAreNotEchoedWhole) {
  Daemon d;
  auto s = stub(d);
  {
    v1::GetJobRequest req;
    v1::Job j;
    auto c = ctx();
    auto st = s->GetJob(c.get(), req, &j);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(st.error_message().find("id must not be empty"), std::string::npos);
  }
  {
    v1::GetJobRequest req;
    req.set_id(std::string(1 << 20, 'x'));
    v1::Job j;
    auto c = ctx();
    auto st = s->GetJob(c.get(), req, &j);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message().size();
    EXPECT_LT(st.error_message().size(), 200u);
    EXPECT_NE(st.error_message().find(std::string(64, 'x') + "…"), std::string::npos);
  }
  {
    v1::GetCampaignSummaryRequest req;
    v1::CampaignSummary sum;
    auto c = ctx();
    auto st = s->GetCampaignSummary(c.get(), req, &sum);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << "an empty campaign id summarises nothing";
    EXPECT_NE(st.error_message().find("campaign_id must not be empty"), std::string::npos);
  }
  {
    // Many merged ids: bounded, and deduplicated in linear time below the bound.
    v1::SubmitCampaignRequest creq;
    *creq.mutable_campaign()->mutable_base() = triaxial(60, 0.005);
    v1::SubmitCampaignResponse cresp;
    auto c = ctx();
    ASSERT_TRUE(s->SubmitCampaign(c.get(), creq, &cresp).ok());
    v1::GetCampaignSummaryRequest req;
    req.set_campaign_id(cresp.campaign_id());
    for (int k = 0; k < 1000; ++k) req.add_merge_campaign_ids(cresp.campaign_id());
    v1::CampaignSummary sum;
    auto c2 = ctx();
    auto st = s->GetCampaignSummary(c2.get(), req, &sum);
    EXPECT_TRUE(st.ok()) << st.error_message();
    EXPECT_EQ(sum.jobs_total(), 1) << "duplicates counted once";
    for (int k = 0; k < 100000; ++k) req.add_merge_campaign_ids("c-" + std::to_string(k));
    auto c3 = ctx();
    st = s->GetCampaignSummary(c3.get(), req, &sum);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(st.error_message().find("at most 1000"), std::string::npos) << st.error_message();
  }
}

}  // namespace
