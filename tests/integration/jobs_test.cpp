// The experiment queue end to end, with a real daemon: submit, run, fetch;
// cancel; kill -9 and restart; concurrent clients; bad specs.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <fstream>
#include <functional>
#include <iterator>
#include <filesystem>
#include <set>
#include <thread>

#include "pendular/v1/experiments.grpc.pb.h"
#include "pendular/v1/tables.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::run;
namespace v1 = pendular::v1;

std::unique_ptr<v1::ExperimentService::Stub> stub(const Daemon& d) {
  return v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
}

std::unique_ptr<grpc::ClientContext> ctx(int seconds = 60) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

// A small dry triaxial: a second or two of work.
v1::ExperimentSpec small_triaxial(int particles = 200, double max_strain = 0.02, std::uint64_t seed = 1) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(particles);
  s.mutable_scene()->set_seed(seed);
  s.mutable_triaxial()->set_confining_pa(20e3);
  s.mutable_triaxial()->set_max_axial_strain(max_strain);
  return s;
}

std::string submit(const Daemon& d, const v1::ExperimentSpec& spec, const std::string& key = "") {
  v1::SubmitExperimentRequest req;
  *req.mutable_spec() = spec;
  req.set_idempotency_key(key);
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return resp.id();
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

v1::Job job(const Daemon& d, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job j;
  auto c = ctx();
  EXPECT_TRUE(stub(d)->GetJob(c.get(), req, &j).ok());
  return j;
}

v1::GetResultsResponse results(const Daemon& d, const std::string& id) {
  v1::GetResultsRequest req;
  req.set_id(id);
  v1::GetResultsResponse r;
  auto c = ctx();
  auto st = stub(d)->GetResults(c.get(), req, &r);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return r;
}

TEST(Jobs, SubmitRunAndFetchResultsThroughTheCli) {
  Daemon d;
  auto sub = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "triaxial", "--particles", "200",
                  "--max-strain", "0.02", "--confining", "20kPa"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
  auto w = run({pendular_path(), "--server", d.address(), "watch", id.id()});
  EXPECT_EQ(w.exit_code, 0) << w.err;
  auto st = run({pendular_path(), "--server", d.address(), "-o", "json", "status", id.id()});
  v1::JobStatus status;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(st.out, &status).ok()) << st.out;
  EXPECT_EQ(status.state(), "succeeded");
  EXPECT_EQ(status.attempts(), 1);
  EXPECT_DOUBLE_EQ(status.progress(), 1.0);
  auto res = run({pendular_path(), "--server", d.address(), "-o", "json", "results", id.id()});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  for (const char* field : {"\"summary\"", "\"series\"", "\"peak_q_pa\"", "\"porosity_initial\"", "\"particle_steps_per_s\""})
    EXPECT_NE(res.out.find(field), std::string::npos) << field;
  auto r = results(d, id.id());
  EXPECT_EQ(r.summary().particles(), 200);
  EXPECT_GT(r.summary().peak_q_pa(), 0);
  ASSERT_GT(r.series_size(), 5);
  EXPECT_NEAR(r.series(r.series_size() - 1).axial_strain(), 0.02, 2e-3);
  const std::string png = d.data_dir() + "/job.png";
  auto plot = run({pendular_path(), "--server", d.address(), "plot", id.id(), "--out", png});
  EXPECT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(Jobs, IdempotencyKeyNeverMakesASecondJob) {
  Daemon d;
  auto a = submit(d, small_triaxial(), "retry-me");
  auto b = submit(d, small_triaxial(), "retry-me");
  EXPECT_EQ(a, b);
  auto c = submit(d, small_triaxial(), "another");
  EXPECT_NE(a, c);
}

// The key is scoped by the spec as the daemon resolves it: another experiment under an old key (a
// client's rerun after the spec, or a default, changed) is run, not answered with the old job.
TEST(Jobs, IdempotencyKeyWithAnotherSpecMakesAnotherJob) {
  Daemon d;
  const auto a = submit(d, small_triaxial(200, 0.02), "rerun");
  EXPECT_EQ(submit(d, small_triaxial(200, 0.02), "rerun"), a);
  const auto b = submit(d, small_triaxial(200, 0.03), "rerun");
  EXPECT_NE(b, a);
  EXPECT_EQ(submit(d, small_triaxial(200, 0.03), "rerun"), b);

  auto campaign = [&](double theta) {
    v1::SubmitCampaignRequest req;
    *req.mutable_campaign()->mutable_base() = small_triaxial();
    req.mutable_campaign()->add_theta_deg(theta);
    req.mutable_campaign()->add_suctions_pa(20e3);
    req.mutable_campaign()->add_confining_pa(10e3);
    req.set_idempotency_key("campaign-rerun");
    v1::SubmitCampaignResponse resp;
    auto c = ctx();
    auto st = stub(d)->SubmitCampaign(c.get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    return resp.campaign_id();
  };
  const auto c0 = campaign(0);
  EXPECT_EQ(campaign(0), c0);
  EXPECT_NE(campaign(40), c0);
}

TEST(Jobs, CancelAQueuedJobAndARunningOne) {
  Daemon d({"--workers", "1"});
  const auto running = submit(d, small_triaxial(400, 0.2));
  const auto queued = submit(d, small_triaxial(200, 0.02));
  // Wait until the first one runs: the second then waits behind it.
  watch(d, running, [](const v1::JobProgress& p) { return p.state() == "running" && p.step() > 0; });
  auto cq = run({pendular_path(), "--server", d.address(), "-o", "json", "cancel", queued});
  ASSERT_EQ(cq.exit_code, 0) << cq.err;
  EXPECT_EQ(job(d, queued).state(), "cancelled");
  auto cr = run({pendular_path(), "--server", d.address(), "cancel", running});
  ASSERT_EQ(cr.exit_code, 0) << cr.err;
  EXPECT_EQ(watch(d, running), "cancelled");
  EXPECT_EQ(job(d, running).state(), "cancelled");
  // Cancelled jobs have no results.
  auto r = run({pendular_path(), "--server", d.address(), "results", running});
  EXPECT_EQ(r.exit_code, 1);
}

TEST(Jobs, KillNineDuringARunThenRestartCompletesExactlyOnce) {
  char tmpl[] = "/tmp/pendular-kill9-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  std::string done_id, killed_id;
  std::string done_results;
  constexpr int kRuns = 20;
  for (int run_i = 0; run_i < kRuns; ++run_i) {
    {
      Daemon d({"--workers", "1"}, dir);
      if (run_i == 0) {
        done_id = submit(d, small_triaxial(150, 0.01));
        ASSERT_EQ(watch(d, done_id), "succeeded");
        done_results = results(d, done_id).SerializeAsString();
      }
      killed_id = submit(d, small_triaxial(300, 0.03, 100 + static_cast<std::uint64_t>(run_i)));
      watch(d, killed_id, [](const v1::JobProgress& p) { return p.state() == "running" && p.step() > 0; });
      ASSERT_EQ(d.stop(SIGKILL, 10), -SIGKILL);
    }
    Daemon d({"--workers", "1"}, dir);
    ASSERT_EQ(watch(d, killed_id), "succeeded") << "run " << run_i;
    auto j = job(d, killed_id);
    EXPECT_EQ(j.attempts(), 2) << "run " << run_i << ": started once, killed, run again once";
    auto r = results(d, killed_id);
    // One attempt's rows, not two: strains increase strictly, no repeats.
    for (int k = 1; k < r.series_size(); ++k)
      ASSERT_GT(r.series(k).axial_strain(), r.series(k - 1).axial_strain()) << "run " << run_i << " row " << k;
    EXPECT_EQ(results(d, done_id).SerializeAsString(), done_results) << "earlier results intact";
    // No job lost: every job ever submitted is accounted for.
    v1::ListJobsRequest lr;
    v1::ListJobsResponse list;
    auto c = ctx();
    ASSERT_TRUE(stub(d)->ListJobs(c.get(), lr, &list).ok());
    EXPECT_EQ(list.jobs_size(), run_i + 2);
    for (const auto& jj : list.jobs()) EXPECT_EQ(jj.state(), "succeeded") << jj.id();
  }
  std::filesystem::remove_all(dir);
}

TEST(Jobs, SigtermDuringARunStopsWithinFiveSecondsAndRequeuesTheJob) {
  char tmpl[] = "/tmp/pendular-term-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  std::string id;
  {
    Daemon d({"--workers", "1"}, dir);
    id = submit(d, small_triaxial(2000, 0.2));
    watch(d, id, [](const v1::JobProgress& p) { return p.state() == "running" && p.step() > 0; });
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(d.stop(SIGTERM, 5.0), 0);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
    EXPECT_NE(d.stderr_text().find("stopped cleanly"), std::string::npos);
  }
  {
    Daemon d({"--workers", "1"}, dir);
    auto j = job(d, id);
    EXPECT_TRUE(j.state() == "queued" || j.state() == "running") << j.state();
    EXPECT_EQ(d.stderr_text().find("did not stop cleanly"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(Jobs, TwentyConcurrentClientsSubmitAndPoll) {
  Daemon d({"--workers", "2"});
  std::vector<std::thread> clients;
  std::vector<std::string> ids(20);
  std::atomic<int> failures{0};
  for (int i = 0; i < 20; ++i)
    clients.emplace_back([&, i] {
      auto s = stub(d);
      v1::SubmitExperimentRequest req;
      *req.mutable_spec() = small_triaxial(60, 0.005, static_cast<std::uint64_t>(i + 1));
      req.set_idempotency_key("client-" + std::to_string(i));
      v1::SubmitExperimentResponse resp;
      auto c = ctx();
      if (!s->SubmitExperiment(c.get(), req, &resp).ok()) {
        ++failures;
        return;
      }
      ids[i] = resp.id();
      // Poll until done.
      for (;;) {
        v1::GetJobRequest g;
        g.set_id(resp.id());
        v1::Job j;
        auto cc = ctx();
        if (!s->GetJob(cc.get(), g, &j).ok()) {
          ++failures;
          return;
        }
        if (j.state() == "succeeded") return;
        if (j.state() == "failed" || j.state() == "cancelled") {
          ++failures;
          return;
        }
        watch(d, resp.id());  // blocks until it ends, no sleeping
      }
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 20u);
}

TEST(Jobs, BadSpecsAreRejectedNamingTheField) {
  Daemon d({"--max-particles", "5000"});
  struct Case {
    std::vector<std::string> args;
    std::string field;
  } cases[] = {
      {{"submit", "triaxial", "--particles", "10"}, "scene.particles"},
      {{"submit", "triaxial", "--particles", "9000"}, "scene.particles"},
      {{"submit", "triaxial", "--max-strain", "2"}, "triaxial.max_axial_strain"},
      {{"submit", "triaxial", "--confining", "-5kPa"}, "triaxial.confining_pa"},
      {{"submit", "triaxial", "--friction", "120"}, "scene.material.friction_deg"},
      {{"submit", "triaxial", "--menisci", "contacts_only", "--theta", "20"}, "fluid.suction_pa"},
      {{"submit", "triaxial", "--menisci", "soggy"}, "fluid.menisci"},
      {{"submit", "isotropic", "--pressure", "1Pa"}, "isotropic.pressure_pa"},
      {{"submit", "swcc", "--suctions", "1kPa,2kPa", "--menisci", "dry"}, "fluid.menisci"},  // a path needs a liquid
      {{"submit", "swcc", "--menisci", "all_admissible"}, "swcc.suctions_pa"},
      {{"submit", "swcc", "--suctions", "1kPa,2kPa", "--menisci", "all_admissible", "--pressure", "50Pa"},
       "swcc.pressure_pa"},
      {{"submit", "triaxial", "--confining", "20 bars"}, "--confining"},
  };
  for (const auto& k : cases) {
    std::vector<std::string> argv = {pendular_path(), "--server", d.address()};
    argv.insert(argv.end(), k.args.begin(), k.args.end());
    auto r = run(argv);
    EXPECT_EQ(r.exit_code, 2) << k.field << ": " << r.err;
    EXPECT_NE(r.err.find(k.field), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // The limit is RESOURCE_EXHAUSTED through the stub.
  v1::SubmitExperimentRequest req;
  *req.mutable_spec() = small_triaxial(9000);
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(st.error_message().find("--max-particles"), std::string::npos);
}

TEST(Jobs, WetTriaxialRunsAndReportsSaturation) {
  Daemon d;
  auto sub = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "triaxial", "--particles", "150",
                  "--max-strain", "0.01", "--confining", "20kPa", "--suction", "20kPa", "--theta", "20", "--menisci",
                  "contacts_only"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
  ASSERT_EQ(watch(d, id.id()), "succeeded") << job(d, id.id()).error();
  auto r = results(d, id.id());
  EXPECT_GT(r.summary().saturation(), 0.0);
  EXPECT_LT(r.summary().saturation(), 0.2);
  // The same sample dry holds no water.
  auto dry = submit(d, small_triaxial(150, 0.01));
  ASSERT_EQ(watch(d, dry), "succeeded");
  EXPECT_EQ(results(d, dry).summary().saturation(), 0.0);
}

// Wet jobs take their scene table from the daemon's table cache: the first builds and stores it,
// a second job on the same scene (same radii, theta, suction, gamma) is served from memory.
TEST(Jobs, WetJobsShareTheDaemonsTableCache) {
  Daemon d;
  auto tables = [&] {
    auto t = pendular::v1::TableService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
    pendular::v1::ListTablesResponse resp;
    auto c = ctx();
    EXPECT_TRUE(t->ListTables(c.get(), pendular::v1::ListTablesRequest{}, &resp).ok());
    return resp;
  };
  EXPECT_EQ(tables().tables_size(), 0);
  const std::vector<std::string> wet = {pendular_path(), "--server", d.address(), "-o", "json", "submit", "isotropic",
                                        "--particles", "120", "--pressure", "10kPa", "--suction", "20kPa", "--theta",
                                        "20", "--menisci", "contacts_only"};
  std::vector<std::string> ids;
  for (int k = 0; k < 2; ++k) {
    auto sub = run(wet);
    ASSERT_EQ(sub.exit_code, 0) << sub.err;
    v1::SubmitExperimentResponse id;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
    ASSERT_EQ(watch(d, id.id()), "succeeded") << job(d, id.id()).error();
    EXPECT_GT(results(d, id.id()).summary().saturation(), 0.0);
    ids.push_back(id.id());
    const auto listed = tables();
    ASSERT_EQ(listed.tables_size(), 1) << "after job " << k + 1;
    EXPECT_NE(listed.tables(0).spec().find("suctions_pa=20000"), std::string::npos) << listed.tables(0).spec();
  }
  ASSERT_EQ(d.stop(SIGTERM, 30), 0);
  const std::string log = d.stderr_text();
  EXPECT_NE(log.find("job " + ids[0] + ": bridge table"), std::string::npos) << log;
  EXPECT_NE(log.find("(built)"), std::string::npos) << log;
  EXPECT_NE(log.find("job " + ids[1] + ": bridge table"), std::string::npos) << log;
  EXPECT_NE(log.find("(memory)"), std::string::npos) << log;
}

// A suction path through the daemon: one row per suction in path order, p held, the Eq. 18 split,
// the rows through `pendular results` (-o csv, table) and Fig. 9 / Fig. 16 through `pendular plot`.
TEST(Jobs, SwccJobRecordsOneRowPerSuctionAndPlots) {
  Daemon d;
  auto sub = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "swcc", "--particles", "200",
                  "--pressure", "10kPa", "--suctions", "20kPa,5kPa,2kPa", "--theta", "20", "--menisci",
                  "contacts_only"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
  ASSERT_EQ(watch(d, id.id()), "succeeded") << job(d, id.id()).error();
  EXPECT_EQ(job(d, id.id()).kind(), "swcc");
  auto r = results(d, id.id());
  ASSERT_EQ(r.series_size(), 3);
  const double path[] = {20e3, 5e3, 2e3};
  for (int i = 0; i < 3; ++i) {
    const auto& row = r.series(i);
    EXPECT_EQ(row.suction_pa(), path[i]);
    EXPECT_NEAR(row.p_pa(), 10e3, 0.015 * 10e3);
    EXPECT_GT(row.menisci(), 0);
    EXPECT_LT(row.p_cap_pa(), 0.0);
    EXPECT_NEAR(row.p_chi_pa() + row.p_gamma_pa(), row.p_cap_pa(), 1e-9 * std::abs(row.p_cap_pa()));
    if (i > 0) {
      EXPECT_GT(row.saturation(), r.series(i - 1).saturation()) << "wetting: S_r rises as u_c falls";
      EXPECT_GT(row.step(), r.series(i - 1).step());
    }
  }
  EXPECT_EQ(r.summary().particles(), 200);
  EXPECT_EQ(r.summary().saturation(), r.series(2).saturation());  // at the path's end
  auto csv = run({pendular_path(), "--server", d.address(), "-o", "csv", "results", id.id()});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("suction_pa,saturation,menisci,", 0), 0u) << csv.out;
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 4) << csv.out;
  EXPECT_NE(csv.out.find("\n20000,"), std::string::npos) << csv.out;
  auto table = run({pendular_path(), "--server", d.address(), "results", id.id()});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("u_c[kPa]"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("S_r[%]"), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find("nan"), std::string::npos) << table.out;
  const std::string png = d.data_dir() + "/swcc.png";
  auto p = run({pendular_path(), "--server", d.address(), "plot", id.id(), "--out", png});
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_TRUE(std::filesystem::exists(png));
  // The job carries its spec (defaults applied), and a second path goes on the same figure.
  const auto j = job(d, id.id());
  EXPECT_EQ(j.spec().fluid().theta_deg(), 20.0);
  EXPECT_EQ(j.spec().swcc().suctions_pa_size(), 3);
  auto sub2 = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "swcc", "--particles", "200",
                   "--pressure", "10kPa", "--suctions", "20kPa,5kPa", "--theta", "60", "--menisci", "all_admissible"});
  ASSERT_EQ(sub2.exit_code, 0) << sub2.err;
  v1::SubmitExperimentResponse id2;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub2.out, &id2).ok()) << sub2.out;
  ASSERT_EQ(watch(d, id2.id()), "succeeded") << job(d, id2.id()).error();
  const std::string both = d.data_dir() + "/swcc-both.svg";
  auto p2 = run({pendular_path(), "--server", d.address(), "plot", id.id(), id2.id(), "--out", both});
  EXPECT_EQ(p2.exit_code, 0) << p2.err;
  std::ifstream in(both);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("all_admissible"), std::string::npos) << "each curve is labelled by theta and mode";
  EXPECT_NE(svg.find("contacts_only"), std::string::npos);
  // Only swcc jobs share a figure.
  auto tri = submit(d, small_triaxial(100, 0.005));
  ASSERT_EQ(watch(d, tri), "succeeded");
  auto mixed = run({pendular_path(), "--server", d.address(), "plot", id.id(), tri, "--out", d.data_dir() + "/m.svg"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("swcc"), std::string::npos) << mixed.err;
}

// The paper's Figs. 13-14: triaxial tests that differ in theta on one figure, the legend naming
// each by theta and the title what they share (suction, sigma3, particles).
TEST(Jobs, TriaxialJobsOverlayOnOneFigureLabelledByWhatSetsThemApart) {
  Daemon d;
  std::vector<std::string> ids;
  for (double theta : {0.0, 40.0}) {
    auto spec = small_triaxial(100, 0.005);
    spec.mutable_fluid()->set_menisci("contacts_then_stretched");
    spec.mutable_fluid()->set_theta_deg(theta);
    spec.mutable_fluid()->set_suction_pa(20e3);
    ids.push_back(submit(d, spec));
  }
  for (const auto& id : ids) ASSERT_EQ(watch(d, id), "succeeded") << job(d, id).error();
  const std::string svg_path = d.data_dir() + "/theta.svg";
  auto p = run({pendular_path(), "--server", d.address(), "plot", ids[0], ids[1], "--out", svg_path});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  std::ifstream in(svg_path);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // One legend entry per job, by its contact angle; both panels draw both curves.
  EXPECT_NE(svg.find("θ = 0°"), std::string::npos) << svg.substr(0, 4000);
  EXPECT_NE(svg.find("θ = 40°"), std::string::npos);
  EXPECT_NE(svg.find("100 particles"), std::string::npos) << "the title says what the jobs share";
  EXPECT_NE(svg.find("20 kPa"), std::string::npos);
  EXPECT_EQ(svg.find(ids[0]), std::string::npos) << "no hashes where a label says more";
  // One triaxial job alone is titled by what it was, not by its id.
  const std::string one = d.data_dir() + "/one.svg";
  auto p1 = run({pendular_path(), "--server", d.address(), "plot", ids[1], "--out", one});
  ASSERT_EQ(p1.exit_code, 0) << p1.err;
  std::ifstream in1(one);
  const std::string svg1((std::istreambuf_iterator<char>(in1)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg1.find("θ = 40°"), std::string::npos);
}

TEST(Jobs, JsonSpecFileThroughProtobufMapping) {
  Daemon d;
  const std::string path = d.data_dir() + "/spec.json";
  std::ofstream(path) << R"({"scene": {"particles": 120, "seed": 7}, "triaxial": {"confining_pa": 15000, "max_axial_strain": 0.01}})";
  auto r = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "triaxial", "-f", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &id).ok());
  EXPECT_EQ(watch(d, id.id()), "succeeded");
  EXPECT_EQ(results(d, id.id()).summary().particles(), 120);
  std::ofstream(path) << R"({"scene": {"particles": "many"}})";
  auto bad = run({pendular_path(), "--server", d.address(), "submit", "triaxial", "-f", path});
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(Jobs, CampaignRunsToASummaryTableAndPlot) {
  Daemon d({"--workers", "2"});
  auto r = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "campaign", "--seeds", "1,2",
                "--confining", "10kPa,20kPa", "--particles", "100", "--max-strain", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::SubmitCampaignResponse c;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &c).ok()) << r.out;
  ASSERT_EQ(c.job_ids_size(), 4);
  for (const auto& id : c.job_ids()) EXPECT_EQ(watch(d, id), "succeeded");
  auto s = run({pendular_path(), "--server", d.address(), "-o", "json", "summary", c.campaign_id()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  v1::CampaignSummary sum;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(s.out, &sum).ok()) << s.out;
  EXPECT_EQ(sum.jobs_succeeded(), 4);
  ASSERT_EQ(sum.rows_size(), 1) << "one dry row";
  EXPECT_EQ(sum.rows(0).jobs(), 4);
  // A dry campaign's c comes with its error (four peaks over two sigma3), so a zero c is visibly zero.
  EXPECT_TRUE(sum.rows(0).has_cohesion_pa());
  EXPECT_TRUE(sum.rows(0).has_cohesion_stderr_pa());
  ASSERT_TRUE(sum.has_dry_cohesion_stderr_pa());
  auto table = run({pendular_path(), "--server", d.address(), "summary", c.campaign_id()});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("dry reference: c = "), std::string::npos) << table.out;
  // One sigma3: no fit, printed n/a (null in JSON), never 0.
  auto one = run({pendular_path(), "--server", d.address(), "-o", "json", "submit", "campaign", "--confining", "20kPa",
                  "--particles", "100", "--max-strain", "0.01"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  v1::SubmitCampaignResponse c1;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(one.out, &c1).ok()) << one.out;
  for (const auto& id : c1.job_ids()) EXPECT_EQ(watch(d, id), "succeeded");
  auto s1 = run({pendular_path(), "--server", d.address(), "-o", "json", "summary", c1.campaign_id()});
  ASSERT_EQ(s1.exit_code, 0) << s1.err;
  EXPECT_NE(s1.out.find("\"cohesion_pa\":null"), std::string::npos) << s1.out;
  EXPECT_NE(s1.out.find("\"friction_deg\":null"), std::string::npos) << s1.out;
  auto t1 = run({pendular_path(), "--server", d.address(), "summary", c1.campaign_id()});
  ASSERT_EQ(t1.exit_code, 0) << t1.err;
  EXPECT_NE(t1.out.find("n/a"), std::string::npos) << t1.out;
  EXPECT_NE(t1.out.find("one sigma3"), std::string::npos) << t1.out;
  const std::string svg = d.data_dir() + "/campaign.svg";
  auto p = run({pendular_path(), "--server", d.address(), "plot", c.campaign_id(), "--out", svg});
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_TRUE(std::filesystem::exists(svg));
}

// A wet campaign and its dry reference, summarised together: per-job failure points in total and
// contact stresses, the merged Mohr–Coulomb rows, and the capillary and failure figures.
TEST(Jobs, WetCampaignMergesWithItsDryReferenceAndPlotsCapillaryAndFailureFigures) {
  Daemon d({"--workers", "2"});
  auto submit_campaign = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{pendular_path(), "--server", d.address(), "-o", "json", "submit", "campaign",
                                  "--confining", "10kPa,20kPa", "--particles", "100", "--max-strain", "0.01"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    v1::SubmitCampaignResponse c;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &c).ok()) << r.out;
    for (const auto& id : c.job_ids()) EXPECT_EQ(watch(d, id), "succeeded") << job(d, id).error();
    return c;
  };
  const auto wet = submit_campaign({"--theta", "0,40", "--suction", "20kPa"});  // wet by default
  const auto dry = submit_campaign({});
  ASSERT_EQ(wet.job_ids_size(), 4);
  ASSERT_EQ(dry.job_ids_size(), 2);
  auto s = run({pendular_path(), "--server", d.address(), "-o", "json", "summary", wet.campaign_id(), dry.campaign_id()});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  v1::CampaignSummary sum;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(s.out, &sum).ok()) << s.out;
  EXPECT_EQ(sum.jobs_total(), 6);
  EXPECT_EQ(sum.jobs_succeeded(), 6);
  ASSERT_EQ(sum.points_size(), 6);
  int wet_points = 0;
  for (const auto& p : sum.points()) {
    EXPECT_GT(p.peak_q_pa(), 0.0);
    if (p.suction_pa() > 0) {
      ++wet_points;
      EXPECT_GT(p.saturation(), 0.0);
      EXPECT_GT(p.p_cont_at_peak_pa(), p.peak_p_pa()) << "menisci pull: contacts carry more than the total";
    } else {
      EXPECT_EQ(p.saturation(), 0.0);
      EXPECT_NEAR(p.p_cont_at_peak_pa(), p.peak_p_pa(), 1e-6 * p.peak_p_pa()) << "dry: contact = total";
    }
  }
  EXPECT_EQ(wet_points, 4);
  // Rows: one per (theta, suction) of the wet campaign plus the dry one (suction 0).
  EXPECT_EQ(sum.rows_size(), 3);
  // With the dry reference: its fit, and each row's cohesion at the dry friction angle (the dry
  // rows' own is zero: the least-squares line passes through the mean of its peaks).
  ASSERT_TRUE(sum.has_dry_friction_deg());
  EXPECT_GT(sum.dry_friction_deg(), 0.0);
  for (const auto& row : sum.rows()) {
    ASSERT_TRUE(row.has_cohesion_at_dry_phi_pa()) << row.ShortDebugString();
    EXPECT_TRUE(std::isfinite(row.cohesion_at_dry_phi_pa()));
    EXPECT_GE(row.cohesion_at_dry_phi_stderr_pa(), 0.0);
  }
  auto wet_only = run({pendular_path(), "--server", d.address(), "-o", "json", "summary", wet.campaign_id()});
  v1::CampaignSummary ws;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(wet_only.out, &ws).ok()) << wet_only.out;
  EXPECT_FALSE(ws.has_dry_friction_deg()) << "no dry jobs, no dry reference";
  for (const auto& row : ws.rows()) EXPECT_FALSE(row.has_cohesion_at_dry_phi_pa());
  // A merged id that does not exist is NOT_FOUND (exit 1 with the id), not silently ignored.
  auto missing = run({pendular_path(), "--server", d.address(), "summary", wet.campaign_id(), "c-000000000000"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("c-000000000000"), std::string::npos) << missing.err;
  for (const std::string fig : {"capillary", "failure"}) {
    const std::string svg = d.data_dir() + "/" + fig + ".svg";
    auto p = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), dry.campaign_id(), "--figure",
                  fig, "--suction", "20kPa", "--confining", "20kPa", "--out", svg});
    EXPECT_EQ(p.exit_code, 0) << p.err;
    EXPECT_TRUE(std::filesystem::exists(svg)) << fig;
  }
  // The capillary figure of a suction the campaign does not hold says so.
  auto none = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), "--figure", "capillary",
                   "--suction", "300kPa", "--out", d.data_dir() + "/none.svg"});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("300 kPa"), std::string::npos) << none.err;
  // --seed keeps one sample's curves; a seed the campaign does not hold says so.
  auto seed1 = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), "--figure", "capillary",
                    "--suction", "20kPa", "--seed", "1", "--out", d.data_dir() + "/seed1.svg"});
  EXPECT_EQ(seed1.exit_code, 0) << seed1.err;
  auto seed7 = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), "--figure", "capillary",
                    "--suction", "20kPa", "--seed", "7", "--out", d.data_dir() + "/seed7.svg"});
  EXPECT_EQ(seed7.exit_code, 1);
  EXPECT_NE(seed7.err.find("seed 7"), std::string::npos) << seed7.err;
  auto bad = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), "--figure", "nope", "--out",
                  d.data_dir() + "/x.svg"});
  EXPECT_EQ(bad.exit_code, 2);
  auto mixed = run({pendular_path(), "--server", d.address(), "plot", wet.campaign_id(), wet.job_ids(0), "--out",
                    d.data_dir() + "/x.svg"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("mix of job and campaign ids"), std::string::npos) << mixed.err;
}

}  // namespace

namespace {

// Same spec, same result through the daemon: a dry and a wet triaxial, cut into 3 chunks
// (scene.particles_per_chunk), on 1 and on 2 threads, give the same series and summary bytes
// (timings aside).
TEST(Jobs, SameSpecSameResultOnOneAndTwoThreads) {
  Daemon d;
  for (bool wet : {false, true}) {
    std::string first;
    for (int threads : {1, 2}) {
      v1::ExperimentSpec s = small_triaxial(300, 0.004, 4);
      s.mutable_scene()->set_particles_per_chunk(100);
      s.mutable_preparation()->set_compaction_friction_deg(2);
      s.set_threads(threads);
      if (wet) {
        s.mutable_fluid()->set_menisci("contacts_then_stretched");
        s.mutable_fluid()->set_suction_pa(20e3);
        s.mutable_fluid()->set_theta_deg(20);
      }
      const std::string id = submit(d, s);
      ASSERT_EQ(watch(d, id), "succeeded") << job(d, id).error();
      v1::GetResultsResponse r = results(d, id);
      ASSERT_GT(r.series_size(), 4);
      if (wet) {
        ASSERT_GT(r.summary().saturation(), 0.0);
      }
      r.mutable_summary()->clear_wall_s();
      r.mutable_summary()->clear_particle_steps_per_s();
      std::string bytes;
      ASSERT_TRUE(r.SerializeToString(&bytes));
      if (threads == 1) {
        first = bytes;
      } else {
        EXPECT_EQ(bytes, first) << (wet ? "wet" : "dry") << " triaxial on 2 threads differs from 1 thread";
      }
    }
  }
}

}  // namespace
