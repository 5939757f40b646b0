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

// `pendular -o json submit ARGS…`, which must succeed: the new job's id ("" after a failed check).
std::string submitted(const Daemon& d, std::vector<std::string> args) {
  args.insert(args.begin(), {"-o", "json", "submit"});
  auto r = cli(d, args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  v1::SubmitExperimentResponse id;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &id).ok()) << r.out;
  return id.id();
}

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
      {{"submit", "triaxial", "--young", "50"}, "--young: 50 has no unit; give one of Pa, kPa, MPa, GPa"},
      {{"submit", "isotropic", "--young", "0"}, "--young: 0 is not a stiffness"},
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
           {"isotropic", "--young", "50"},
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
  const std::string id = submitted(d, {"triaxial", "--particles", "100", "--max-strain", "0.002", "--confining", "50kpa"});
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(job(d, id).spec().triaxial().confining_pa(), 50e3);
  auto r = run({pendular_run_path(), "triaxial", "--particles", "100", "--max-strain", "0.002", "--confining", "50KPA"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"triaxial\""), std::string::npos) << r.out.substr(0, 600);  // (the scale: units_tests)
}

// --young sets the contact law's Y in both programs, with a unit; outside core's range it is exit 2
// naming the flag.
TEST(Defaults, YoungsModulusIsAFlagOfBothPrograms) {
  Daemon d;
  const std::string id = submitted(d, {"triaxial", "--particles", "100", "--max-strain", "0.002", "--young", "0.1GPa"});
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(job(d, id).spec().scene().material().young_pa(), 1e8);
  auto r = run({pendular_run_path(), "isotropic", "--particles", "100", "--pressure", "10kPa", "--young", "1Pa"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--young"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

// Jobs you can read: `jobs` lists newest first with each job's kind, liquid and sigma3; `status`
// and `results` say the same; a wet series carries its suction; an swcc's results print no
// triaxial columns.
TEST(Defaults, JobsSayWhatEachJobIs) {
  Daemon d;
  auto submit = [&](std::vector<std::string> args) {
    const std::string id = submitted(d, std::move(args));
    EXPECT_EQ(wait_done(d, id), "succeeded") << job(d, id).error();
    return id;
  };
  const std::string dry = submit({"triaxial", "--particles", "100", "--max-strain", "0.003"});
  const std::string wet = submit({"triaxial", "--particles", "100", "--max-strain", "0.003", "--suction", "20kPa",
                                  "--theta", "30", "--confining", "10kPa"});
  const std::string path = submit({"swcc", "--particles", "100", "--suctions", "20kPa,5kPa", "--theta", "30"});
  auto list = cli(d, {"-o", "json", "jobs"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto at = [&](const std::string& id) { return list.out.find(id); };
  ASSERT_NE(at(dry), std::string::npos) << list.out;
  EXPECT_LT(at(path), at(wet)) << "newest first";
  EXPECT_LT(at(wet), at(dry)) << "newest first";
  auto oldest = cli(d, {"-o", "json", "jobs", "--oldest-first"});
  EXPECT_LT(oldest.out.find(dry), oldest.out.find(wet)) << oldest.out;
  auto one = cli(d, {"-o", "json", "jobs", "--limit", "1"});
  EXPECT_NE(one.out.find(path), std::string::npos) << "the newest: " << one.out;
  EXPECT_EQ(one.out.find(dry), std::string::npos) << one.out;
  auto status = cli(d, {"-o", "json", "status", wet});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  v1::JobStatus st;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(status.out, &st).ok()) << status.out;
  EXPECT_EQ(st.kind(), "triaxial");
  EXPECT_EQ(st.menisci(), "contacts_then_stretched");
  EXPECT_EQ(st.theta_deg(), 30.0);
  EXPECT_EQ(st.suction_pa(), 20e3);
  EXPECT_EQ(st.confining_pa(), 10e3);
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(cli(d, {"-o", "json", "status", dry}).out, &st).ok());
  EXPECT_EQ(st.menisci(), "dry");
  EXPECT_FALSE(st.has_theta_deg()) << "a dry job has no theta";
  EXPECT_FALSE(st.has_suction_pa());
  auto table = cli(d, {"jobs"});
  for (const char* col : {"kind", "menisci", "theta_deg", "suction_pa", "confining_pa", "campaign_id"})
    EXPECT_NE(table.out.find(col), std::string::npos) << col << "\n" << table.out;
  // The wet series' suction column is the test's suction.
  auto csv = cli(d, {"-o", "csv", "results", wet});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto header = csv.out.substr(0, csv.out.find('\n'));
  std::size_t col = 0;
  for (std::size_t pos = 0; pos < header.find("suction_pa"); ++pos) col += header[pos] == ',';
  ASSERT_NE(header.find("suction_pa"), std::string::npos) << header;
  const std::string row = csv.out.substr(header.size() + 1, csv.out.find('\n', header.size() + 1) - header.size() - 1);
  std::size_t start = 0;
  for (std::size_t k = 0; k < col; ++k) start = row.find(',', start) + 1;
  EXPECT_EQ(std::stod(row.substr(start)), 20e3) << header << "\n" << row;
  // Results say what the job is; a suction path prints no triaxial columns.
  auto res = cli(d, {"results", path});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.out.find("swcc"), std::string::npos) << res.out;
  EXPECT_EQ(res.out.find("peak_q_pa"), std::string::npos) << res.out;
  EXPECT_EQ(res.out.find("phi_peak_deg"), std::string::npos) << res.out;
  auto tri = cli(d, {"results", wet});
  EXPECT_NE(tri.out.find("peak_q_pa"), std::string::npos) << tri.out;
  EXPECT_NE(tri.out.find("contacts_then_stretched"), std::string::npos) << tri.out;
}

}  // namespace
