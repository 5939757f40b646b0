// Defaults that give the paper's science, through the CLI and a real daemon, and through
// pendular-run: a suction or a theta without a meniscus mode runs wet (contacts_then_stretched),
// dry named with them is refused naming both fields, and a dimensional value without a unit is
// refused naming the units (exit 2, one line) by both programs, with the same units accepted.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "pendular/v1/experiments.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::pendular_run_path;
using pendular::testing::run;
using pendular::testing::RunResult;
namespace v1 = pendular::v1;

std::unique_ptr<v1::ExperimentService::Stub> stub(const Daemon& d) {
  return v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
}

std::unique_ptr<grpc::ClientContext> ctx(int seconds = 60) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return c;
}

v1::Job job(const Daemon& d, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job j;
  auto c = ctx();
  EXPECT_TRUE(stub(d)->GetJob(c.get(), req, &j).ok());
  return j;
}

std::string wait_done(const Daemon& d, const std::string& id) {
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(600));
  v1::WatchJobRequest req;
  req.set_id(id);
  auto reader = stub(d)->WatchJob(&c, req);
  v1::JobProgress p;
  std::string state;
  while (reader->Read(&p)) state = p.state();
  reader->Finish();
  return state;
}

RunResult cli(const Daemon& d, std::vector<std::string> args) {
  args.insert(args.begin(), {pendular_path(), "--server", d.address()});
  return run(args);
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A suction without a mode is the paper's wet test, in the job as run and in its result.
TEST(Defaults, ASuctionWithoutAModeRunsWetThroughTheDaemon) {
  Daemon d;
  auto sub = cli(d, {"-o", "json", "submit", "triaxial", "--particles", "120", "--max-strain", "0.005", "--confining",
                     "20kPa", "--suction", "20kpa", "--theta", "20"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
  EXPECT_EQ(job(d, id.id()).spec().fluid().menisci(), "contacts_then_stretched");
  ASSERT_EQ(wait_done(d, id.id()), "succeeded") << job(d, id.id()).error();
  v1::GetResultsRequest req;
  req.set_id(id.id());
  v1::GetResultsResponse r;
  auto c = ctx();
  ASSERT_TRUE(stub(d)->GetResults(c.get(), req, &r).ok());
  EXPECT_GT(r.summary().saturation(), 0.0) << "wet: the menisci hold water";
  // Nothing of the liquid given: dry, as before.
  auto dry = cli(d, {"-o", "json", "submit", "triaxial", "--particles", "120", "--max-strain", "0.005"});
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(dry.out, &id).ok()) << dry.out;
  EXPECT_EQ(job(d, id.id()).spec().fluid().menisci(), "dry");
  EXPECT_FALSE(job(d, id.id()).spec().fluid().has_theta_deg());
}

// A campaign's suctions run wet by default; a suction of 0 is its dry reference, one job per
// (sigma3, seed) without a theta.
TEST(Defaults, ACampaignRunsWetWithItsDryReference) {
  Daemon d;
  auto sub = cli(d, {"-o", "json", "submit", "campaign", "--particles", "100", "--max-strain", "0.005", "--theta",
                     "0,40", "--suction", "0,20kPa", "--confining", "10kPa,20kPa"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitCampaignResponse c;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &c).ok()) << sub.out;
  ASSERT_EQ(c.job_ids_size(), 2 + 4) << "2 dry (one per sigma3) + 2 theta x 2 sigma3 wet";
  int dry = 0, wet = 0;
  for (const auto& id : c.job_ids()) {
    const auto j = job(d, id);
    if (j.spec().fluid().suction_pa() == 0) {
      ++dry;
      EXPECT_EQ(j.spec().fluid().menisci(), "dry");
      EXPECT_FALSE(j.spec().fluid().has_theta_deg()) << "a dry job carries no theta";
    } else {
      ++wet;
      EXPECT_EQ(j.spec().fluid().menisci(), "contacts_then_stretched");
    }
  }
  EXPECT_EQ(dry, 2);
  EXPECT_EQ(wet, 4);
  // theta without any suction asks for a wet campaign that cannot be run.
  auto no_suction = cli(d, {"submit", "campaign", "--theta", "0,40"});
  EXPECT_EQ(no_suction.exit_code, 2) << no_suction.err;
  EXPECT_NE(no_suction.err.find("campaign.suctions_pa"), std::string::npos) << no_suction.err;
  EXPECT_EQ(lines(no_suction.err), 1) << no_suction.err;
}

// dry with a suction or a theta: INVALID_ARGUMENT naming both (CLI exit 2, one line).
TEST(Defaults, DryWithASuctionOrAThetaIsRefusedNamingBoth) {
  Daemon d;
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> named;
  } cases[] = {
      {{"submit", "triaxial", "--menisci", "dry", "--suction", "20kPa"}, {"fluid.menisci", "fluid.suction_pa"}},
      {{"submit", "triaxial", "--menisci", "dry", "--theta", "20"}, {"fluid.menisci", "fluid.theta_deg"}},
      {{"submit", "isotropic", "--menisci", "dry", "--suction", "5kPa"}, {"fluid.menisci", "fluid.suction_pa"}},
      {{"submit", "swcc", "--menisci", "dry", "--suctions", "1kPa,2kPa"}, {"fluid.menisci", "swcc.suctions_pa"}},
      {{"submit", "campaign", "--menisci", "dry", "--suction", "20kPa"}, {"fluid.menisci", "campaign.suctions_pa"}},
      {{"submit", "triaxial", "--theta", "20"}, {"fluid.suction_pa"}},  // theta: wet, which needs a suction
  };
  for (const auto& k : cases) {
    auto r = cli(d, k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args[1] << ": " << r.err;
    for (const auto& f : k.named) EXPECT_NE(r.err.find(f), std::string::npos) << f << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  // The same through the stub: INVALID_ARGUMENT.
  v1::SubmitExperimentRequest req;
  req.mutable_spec()->mutable_triaxial();
  req.mutable_spec()->mutable_fluid()->set_menisci("dry");
  req.mutable_spec()->mutable_fluid()->set_suction_pa(20e3);
  v1::SubmitExperimentResponse resp;
  auto c = ctx();
  const auto st = stub(d)->SubmitExperiment(c.get(), req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("fluid.suction_pa"), std::string::npos) << st.error_message();
}

// pendular-run decides as the daemon does (core's choice): dry with a suction is refused naming
// both flags. (A wet run without --menisci is tested through the daemon above: the same function.)
TEST(Defaults, PendularRunRefusesDryWithASuction) {
  for (const auto& extra : std::vector<std::vector<std::string>>{{"--suction", "20kPa"}, {"--theta", "20"}}) {
    std::vector<std::string> argv = {pendular_run_path(), "triaxial", "--particles", "100", "--menisci", "dry"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto r = run(argv);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--menisci"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
}

// Bare numbers for dimensional values: exit 2 naming the units, in both programs.
TEST(Defaults, BareNumbersAreRefusedByBothPrograms) {
  Daemon d;
  struct Case {
    std::vector<std::string> args;
    std::string message;
  } daemon_cases[] = {
      {{"submit", "triaxial", "--suction", "20"}, "--suction: 20 has no unit; give one of Pa, kPa, MPa"},
      {{"submit", "triaxial", "--confining", "20000"}, "--confining: 20000 has no unit; give one of Pa, kPa, MPa"},
      {{"submit", "campaign", "--suction", "0,20"}, "--suction[1]: 20 has no unit"},
      {{"bridge", "at", "--r1", "1", "--r2", "1mm", "--suction", "20kPa", "--theta", "20", "--distance", "0um"},
       "--r1: 1 has no unit; give one of m, mm, um, µm, nm"},
      {{"table", "build", "--theta", "20", "--rmin", "0.02", "--rmax", "0.03mm", "--suction", "20kPa"},
       "--rmin: 0.02 has no unit"},
  };
  for (const auto& k : daemon_cases) {
    auto r = cli(d, k.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(k.message), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"triaxial", "--confining", "20"}, {"triaxial", "--suction", "20"}, {"isotropic", "--pressure", "10000"},
           {"swcc", "--suctions", "1kPa,2", "--menisci", "contacts_only"}}) {
    std::vector<std::string> argv = {pendular_run_path()};
    argv.insert(argv.end(), args.begin(), args.end());
    auto r = run(argv);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("has no unit; give one of Pa, kPa, MPa"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
}

// The same spellings of a unit are accepted by both: 50kpa is 50 kPa in the CLI and in pendular-run.
TEST(Defaults, UnitsAreCaseInsensitiveInBothPrograms) {
  Daemon d;
  auto sub = cli(d, {"-o", "json", "submit", "triaxial", "--particles", "100", "--max-strain", "0.002", "--confining",
                     "50kpa"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  v1::SubmitExperimentResponse id;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(sub.out, &id).ok()) << sub.out;
  EXPECT_EQ(job(d, id.id()).spec().triaxial().confining_pa(), 50e3);
  auto r = run({pendular_run_path(), "triaxial", "--particles", "100", "--max-strain", "0.002", "--confining", "50KPA"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"triaxial\""), std::string::npos) << r.out.substr(0, 600);  // (the scale: units_tests)
}

}  // namespace
