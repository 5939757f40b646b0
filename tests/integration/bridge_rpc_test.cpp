// BridgeService end to end: answers through the stub and the CLI, the CLI's
// JSON field names, INVALID_ARGUMENT naming the field, and a daemon that
// keeps serving after bad input.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <algorithm>

#include "pendular/v1/bridge.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::run;
namespace v1 = pendular::v1;

// One daemon for the whole suite: the bridge service is stateless.
class BridgeRpc : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { daemon_ = new Daemon(); }
  static void TearDownTestSuite() {
    delete daemon_;
    daemon_ = nullptr;
  }
  std::unique_ptr<v1::BridgeService::Stub> stub() {
    return v1::BridgeService::NewStub(grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()));
  }
  static std::unique_ptr<grpc::ClientContext> ctx() {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return c;
  }
  pendular::testing::RunResult cli(std::vector<std::string> args) {
    std::vector<std::string> argv = {pendular_path(), "--server", daemon_->address()};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv);
  }
  // Parses a JSON object and returns its keys.
  static std::set<std::string> keys(const std::string& json) {
    google::protobuf::Struct s;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << json;
    std::set<std::string> out;
    for (const auto& [k, v] : s.fields()) out.insert(k);
    return out;
  }
  static Daemon* daemon_;
};
Daemon* BridgeRpc::daemon_ = nullptr;

v1::BridgeConditions dimensionless(double r, double theta, double ustar) {
  v1::BridgeConditions c;
  c.set_theta_deg(theta);
  c.mutable_dimensionless()->set_r(r);
  c.mutable_dimensionless()->set_ustar(ustar);
  return c;
}

TEST_F(BridgeRpc, SolveThroughStubGivesAPhysicalBridge) {
  v1::SolveBridgeRequest req;
  *req.mutable_conditions() = dimensionless(2, 20, 100);
  req.set_delta1_deg(10);
  v1::SolveBridgeResponse resp;
  auto c = ctx();
  ASSERT_TRUE(stub()->Solve(c.get(), req, &resp).ok());
  EXPECT_EQ(resp.geometry().status(), "ok");
  EXPECT_TRUE(resp.bridge().physical());
  EXPECT_GT(resp.bridge().volume(), 0);
  EXPECT_GT(resp.bridge().force(), 0);
  EXPECT_EQ(resp.bridge().method(), "fast");
  // Eq. (11): tr pi* = S*.
  EXPECT_NEAR(2 * resp.bridge().pi_rr() + resp.bridge().pi_zz(), resp.bridge().surface(),
              1e-12 * resp.bridge().surface());
}

TEST_F(BridgeRpc, BadInputNamesTheFieldAndTheDaemonKeepsServing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double r, theta, ustar, delta1;
    std::string field;
  } cases[] = {
      {0.5, 20, 100, 10, "r"},          {nan, 20, 100, 10, "r"},        {2, 90, 100, 10, "theta_deg"},
      {2, -1, 100, 10, "theta_deg"},    {2, 20, -1, 10, "ustar"},       {2, 20, inf, 10, "ustar"},
      {2, 20, 100, 75, "delta1_deg"},   {2, 20, 100, 0, "delta1_deg"},  {2, 20, 100, nan, "delta1_deg"},
  };
  for (const auto& k : cases) {
    v1::SolveBridgeRequest req;
    *req.mutable_conditions() = dimensionless(k.r, k.theta, k.ustar);
    req.set_delta1_deg(k.delta1);
    v1::SolveBridgeResponse resp;
    auto c = ctx();
    auto st = stub()->Solve(c.get(), req, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << k.field;
    EXPECT_EQ(st.error_message().rfind(k.field + " must be in", 0), 0u) << st.error_message();
  }
  v1::SolveBridgeRequest no_pair;
  no_pair.set_delta1_deg(10);
  v1::SolveBridgeResponse resp;
  auto c = ctx();
  auto st = stub()->Solve(c.get(), no_pair, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("conditions"), std::string::npos);
  // Still serving.
  auto h = cli({"health"});
  EXPECT_EQ(h.exit_code, 0) << h.err;
}

TEST_F(BridgeRpc, TooSmallReferenceStepIsRefusedNotRunForMinutes) {
  v1::SolveBridgeRequest req;
  *req.mutable_conditions() = dimensionless(1, 0, 10);
  req.set_delta1_deg(10);
  req.mutable_solver()->set_method("reference");
  req.mutable_solver()->set_dz(1e-9);
  v1::SolveBridgeResponse resp;
  auto c = ctx();
  auto st = stub()->Solve(c.get(), req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("solver.dz"), std::string::npos);
}

TEST_F(BridgeRpc, CliSolveJsonHasExactlyTheDocumentedFields) {
  auto r = cli({"-o", "json", "bridge", "solve", "--r", "2", "--theta", "20", "--ustar", "100", "--delta1", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::set<std::string> want = {"r",      "theta_deg", "ustar",  "delta1_deg", "delta2_deg",
                                      "distance", "volume",  "force",  "surface",    "pi_rr",
                                      "pi_zz",  "energy",    "neck_radius", "physical", "method"};
  EXPECT_EQ(keys(r.out), want) << r.out;
}

TEST_F(BridgeRpc, CliAtGivesStableBridgeAtThatDistance) {
  auto r = cli({"-o", "json", "bridge", "at", "--r", "2", "--theta", "20", "--ustar", "10", "--distance", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto k = keys(r.out);
  EXPECT_TRUE(k.count("stable")) << r.out;
  EXPECT_TRUE(k.count("distance"));
  v1::Bridge b;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &b).ok());
  EXPECT_NEAR(b.distance(), 0.01, 1e-12);
  EXPECT_TRUE(b.stable());
  EXPECT_TRUE(b.physical());
}

TEST_F(BridgeRpc, CliAtBeyondRupturePrintsExistsFalse) {
  auto rup = cli({"-o", "json", "bridge", "rupture", "--r", "2", "--theta", "20", "--ustar", "10"});
  ASSERT_EQ(rup.exit_code, 0) << rup.err;
  EXPECT_EQ(keys(rup.out), (std::set<std::string>{"rupture_distance", "delta1_deg"})) << rup.out;
  v1::RuptureSummary s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(rup.out, &s).ok());
  ASSERT_GT(s.rupture_distance(), 0);

  auto beyond = cli({"-o", "json", "bridge", "at", "--r", "2", "--theta", "20", "--ustar", "10", "--distance",
                     std::to_string(s.rupture_distance() * 1.01)});
  ASSERT_EQ(beyond.exit_code, 0) << beyond.err;
  EXPECT_EQ(keys(beyond.out), (std::set<std::string>{"exists", "rupture_distance"})) << beyond.out;
  v1::NoBridge none;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(beyond.out, &none).ok());
  EXPECT_FALSE(none.exists());
  EXPECT_DOUBLE_EQ(none.rupture_distance(), s.rupture_distance());
}

TEST_F(BridgeRpc, CliDimensionalInputGivesNewtonsAndCubicMetres) {
  auto r = cli({"-o", "json", "bridge", "at", "--r1", "0.0145mm", "--r2", "29um", "--suction", "20kPa", "--theta",
                "20", "--distance", "0um"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::Bridge b;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &b).ok());
  EXPECT_NEAR(b.r(), 2.0, 1e-12);
  EXPECT_NEAR(b.ustar(), 20e3 * 29e-6 / 0.073, 1e-9);
  EXPECT_NEAR(b.force_n(), b.force() * 2 * M_PI * 0.073 * 29e-6, 1e-18);
  EXPECT_NEAR(b.volume_m3(), b.volume() * std::pow(29e-6, 3), 1e-30);
}

TEST_F(BridgeRpc, CliBadInputExitsTwoWithOneLine) {
  for (std::vector<std::string> args :
       {std::vector<std::string>{"bridge", "solve", "--r", "0.5", "--theta", "20", "--ustar", "1", "--delta1", "5"},
        {"bridge", "solve", "--r", "2", "--theta", "20", "--ustar", "1", "--delta1", "5", "--method", "magic"},
        {"bridge", "at", "--r", "2", "--theta", "120", "--ustar", "1", "--distance", "0"},
        {"bridge", "at", "--r", "2", "--theta", "20", "--ustar", "1", "--r1", "1mm", "--distance", "0"},
        {"bridge", "at", "--r1", "1mm", "--r2", "2mm", "--suction", "20 bar", "--theta", "20", "--distance", "0um"},
        {"bridge", "rupture", "--r", "2", "--theta", "20"},
        {"bridge", "sweep", "--r", "2", "--theta", "20", "--ustar", "1", "--points", "1"},
        {"bridge", "compare", "--r", "2", "--theta", "20", "--volume", "-1", "--distance", "0"}}) {
    auto r = cli(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(cli({"health"}).exit_code, 0);
}

TEST_F(BridgeRpc, CliSweepLabelsEveryPoint) {
  auto r = cli({"-o", "csv", "bridge", "sweep", "--r", "2", "--theta", "20", "--ustar", "10", "--points", "40"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int stable = 0, unstable = 0, rows = 0;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    ++rows;
    stable += line.find(",stable") != std::string::npos;
    unstable += line.find(",unstable") != std::string::npos;
  }
  EXPECT_EQ(rows, 40);
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
}

TEST_F(BridgeRpc, CliCompareListsTheThreeModels) {
  auto r = cli({"-o", "json", "bridge", "compare", "--r", "1", "--theta", "10", "--volume", "1e-3", "--distance", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  v1::CompareResponse c;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &c).ok()) << r.out;
  ASSERT_EQ(c.models_size(), 3);
  EXPECT_NEAR(c.bridge().volume(), 1e-3, 1e-12);
  EXPECT_NEAR(c.bridge().distance(), 0.01, 1e-12);
  for (const auto& m : c.models()) EXPECT_GT(m.force(), 0) << m.model();
}

}  // namespace
