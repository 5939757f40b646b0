// TableService end to end: build and query through the CLI, the cache hit
// after a restart, one build for concurrent clients, exports, bad specs.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "pendular/v1/bridge.pb.h"
#include "pendular/v1/tables.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::run;
namespace v1 = pendular::v1;

std::set<std::string> keys(const std::string& json) {
  google::protobuf::Struct s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << json;
  std::set<std::string> out;
  for (const auto& [k, v] : s.fields()) out.insert(k);
  return out;
}

pendular::testing::RunResult cli(const Daemon& d, std::vector<std::string> args) {
  std::vector<std::string> argv = {pendular_path(), "--server", d.address()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv);
}

const std::vector<std::string> kBuild = {"-o",    "json",     "table",   "build",   "--theta",    "20",
                                         "--rmin", "0.02mm", "--rmax", "0.03mm", "--suction", "20kPa",
                                         "--accuracy", "1e-2"};

v1::TableBuildSummary build(const Daemon& d) {
  auto r = cli(d, kBuild);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  v1::TableBuildSummary s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &s).ok()) << r.out;
  EXPECT_EQ(keys(r.out), (std::set<std::string>{"id", "nodes", "build_s", "max_rel_err", "cached"})) << r.out;
  return s;
}

TEST(TableRpc, BuildThenQueryGivesTheBridgeAtFieldsPlusErrorBound) {
  Daemon d;
  auto s = build(d);
  EXPECT_FALSE(s.cached());
  EXPECT_GT(s.nodes(), 0);
  EXPECT_LE(s.max_rel_err(), 1e-2);
  // u* = u_c R2 / gamma for R2 = 25 um.
  const std::string ustar = std::to_string(20e3 * 25e-6 / 0.073);
  auto q = cli(d, {"-o", "json", "table", "query", s.id(), "--r", "1.2", "--ustar", ustar, "--distance", "0.001"});
  ASSERT_EQ(q.exit_code, 0) << q.err;
  auto at = cli(d, {"-o", "json", "bridge", "at", "--r", "1.2", "--theta", "20", "--ustar", ustar, "--distance", "0.001"});
  ASSERT_EQ(at.exit_code, 0) << at.err;
  auto want = keys(at.out);
  want.insert("error_bound");
  EXPECT_EQ(keys(q.out), want) << q.out;
  v1::Bridge from_table, exact;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(q.out, &from_table).ok());
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(at.out, &exact).ok());
  EXPECT_NEAR(from_table.force(), exact.force(), 1e-2 * exact.force());
  EXPECT_NEAR(from_table.volume(), exact.volume(), 1e-2 * exact.volume());
  EXPECT_NEAR(from_table.energy(), exact.energy(), 1e-2 * std::abs(exact.energy()));
  // Beyond rupture: the same shape as `bridge at`.
  auto far = cli(d, {"-o", "json", "table", "query", s.id(), "--r", "1.2", "--ustar", ustar, "--distance", "5"});
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_EQ(keys(far.out), (std::set<std::string>{"exists", "rupture_distance"})) << far.out;
  // Outside the table's domain: exit 2, naming the variable.
  auto out = cli(d, {"table", "query", s.id(), "--r", "1.2", "--ustar", "5000", "--distance", "0"});
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.err.find("ustar"), std::string::npos) << out.err;
  auto missing = cli(d, {"table", "query", "0123456789abcdef", "--r", "1", "--ustar", "7", "--distance", "0"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("0123456789abcdef"), std::string::npos);
}

TEST(TableRpc, CacheIsHitAfterARestart) {
  char tmpl[] = "/tmp/pendular-tables-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  std::string id;
  {
    Daemon d({}, dir);
    auto s = build(d);
    EXPECT_FALSE(s.cached());
    id = s.id();
    EXPECT_EQ(d.stop(SIGTERM, 5), 0);
  }
  {
    Daemon d({}, dir);
    auto s = build(d);
    EXPECT_TRUE(s.cached()) << "served from the store after a restart";
    EXPECT_EQ(s.id(), id);
    auto list = cli(d, {"-o", "csv", "table", "list"});
    EXPECT_NE(list.out.find(id), std::string::npos) << list.out;
  }
  std::filesystem::remove_all(dir);
}

TEST(TableRpc, ConcurrentClientsBuildOneSpecOnce) {
  Daemon d;
  std::vector<pendular::testing::RunResult> results(3);
  std::vector<std::thread> threads;
  for (int i = 0; i < 3; ++i) threads.emplace_back([&, i] { results[i] = cli(d, kBuild); });
  for (auto& t : threads) t.join();
  int built = 0;
  std::set<std::string> ids;
  for (const auto& r : results) {
    ASSERT_EQ(r.exit_code, 0) << r.err;
    v1::TableBuildSummary s;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &s).ok());
    built += !s.cached();
    ids.insert(s.id());
  }
  EXPECT_EQ(built, 1);
  EXPECT_EQ(ids.size(), 1u);
}

TEST(TableRpc, ExportsYadeFilesAndCsv) {
  Daemon d;
  auto s = build(d);
  const std::string dir = d.data_dir() + "/yade-out";
  auto r = cli(d, {"table", "export", s.id(), "--format", "yade", "--dir", dir, "--ustar-range", "1:10",
                   "--ustar-points", "5", "--distance-points", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"M(r=1)", "M(r=1.1)", "M(r=1.25)", "M(r=1.5)", "M(r=1.75)", "M(r=2)", "M(r=3)", "M(r=4)",
                           "M(r=5)", "M(r=10)"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  std::ifstream f(dir + "/M(r=2)");
  double r_in_file = 0;
  int groups = 0;
  f >> r_in_file >> groups;
  EXPECT_DOUBLE_EQ(r_in_file, 2.0);
  EXPECT_EQ(groups, 4);
  auto csv = cli(d, {"table", "export", s.id(), "--format", "csv", "--dir", d.data_dir() + "/csv-out"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_FALSE(csv.out.empty());
}

TEST(TableRpc, BadSpecsExitTwoNamingTheField) {
  Daemon d;
  for (std::vector<std::string> args :
       {std::vector<std::string>{"table", "build", "--theta", "95", "--rmin", "0.02mm", "--rmax", "0.03mm", "--suction", "20kPa"},
        {"table", "build", "--theta", "20", "--rmin", "0.03mm", "--rmax", "0.02mm", "--suction", "20kPa"},
        {"table", "build", "--theta", "20", "--rmin", "0.02mm", "--rmax", "0.03mm", "--suction", "-5kPa"},
        {"table", "build", "--theta", "20", "--rmin", "0.02mm", "--rmax", "0.03mm"},
        {"table", "build", "--theta", "20", "--rmin", "0.02 furlongs", "--rmax", "0.03mm", "--suction", "1kPa"}}) {
    auto r = cli(d, args);
    EXPECT_EQ(r.exit_code, 2) << args[3] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(cli(d, {"health"}).exit_code, 0);
}

// Issue 13: wide gradings build; where a pair has no admissible bridge the query says so (not an
// error); the Yade export covers the scene with a margin and says what it covers; an export that
// would leave a Yade group empty is an argument fault naming ustar_min.
TEST(TableRpc, WideGradingBuildsAndAnswersNoAdmissibleBridge) {
  Daemon d;
  // The reproduction (failed with INTERNAL before).
  auto repro = cli(d, {"-o", "json", "table", "build", "--theta", "20", "--rmin", "0.01mm", "--rmax", "0.1mm",
                       "--suction", "10kPa", "--accuracy", "1e-3"});
  ASSERT_EQ(repro.exit_code, 0) << repro.err;
  // Low suction: the largest pairs (r near 20, u* near 1 kPa x 20 um / gamma) have no admissible
  // contact bridge.
  auto low = cli(d, {"-o", "json", "table", "build", "--theta", "20", "--rmin", "1um", "--rmax", "20um", "--suction",
                     "1kPa", "--accuracy", "1e-3"});
  ASSERT_EQ(low.exit_code, 0) << low.err;
  v1::TableBuildSummary s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(low.out, &s).ok()) << low.out;
  EXPECT_LE(s.max_rel_err(), 0.5e-3);
  const std::string umax = "0.2739";  // just below u_c Rmax / gamma = 0.27397, reached up to r = 19.99
  auto q = cli(d, {"-o", "json", "table", "query", s.id(), "--r", "19.9", "--ustar", umax, "--distance", "0"});
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(keys(q.out), (std::set<std::string>{"exists", "rupture_distance", "reason"})) << q.out;
  EXPECT_NE(q.out.find("no_admissible_bridge"), std::string::npos) << q.out;
  // Equal spheres at the same u*: a bridge.
  auto eq = cli(d, {"-o", "json", "table", "query", s.id(), "--r", "1", "--ustar", umax, "--distance", "0"});
  ASSERT_EQ(eq.exit_code, 0) << eq.err;
  EXPECT_NE(eq.out.find("\"force\""), std::string::npos) << eq.out;
  // Out of the domain is still an error (exit 2), and a different one.
  auto out = cli(d, {"table", "query", s.id(), "--r", "20", "--ustar", "0.05", "--distance", "0"});
  EXPECT_EQ(out.exit_code, 2) << out.err;
  // The blanket of the issue: builds to its target (it printed max_rel_err 5.37 with exit 0).
  auto bl = cli(d, {"-o", "json", "table", "build", "--blanket", "--theta", "20", "--rmin", "0.029mm", "--rmax",
                    "0.087mm", "--suction", "10kPa", "--accuracy", "1e-2"});
  ASSERT_EQ(bl.exit_code, 0) << bl.err;
  v1::TableBuildSummary b;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(bl.out, &b).ok()) << bl.out;
  EXPECT_LE(b.max_rel_err(), 0.5e-2);
}

TEST(TableRpc, YadeExportHasAMarginAndEmptyGroupsAreArgumentFaults) {
  Daemon d;
  auto s = build(d);  // R in [0.02, 0.03] mm at 20 kPa: u* in [5.48, 8.22]
  const std::string dir = d.data_dir() + "/yade-default";
  auto r = cli(d, {"table", "export", s.id(), "--format", "yade", "--dir", dir, "--ustar-points", "4",
                   "--distance-points", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double a = 0, b = 0, c = 0, e = 0;
  const auto at = r.err.find("uc* rows cover [");
  ASSERT_NE(at, std::string::npos) << r.err;
  ASSERT_EQ(std::sscanf(r.err.c_str() + at, "uc* rows cover [%lf, %lf]; the table covers u* in [%lf, %lf]", &a, &b, &c,
                        &e),
            4)
      << r.err;
  EXPECT_NEAR(c, 20e3 * 0.02e-3 / 0.073, 1e-6 * c);
  EXPECT_NEAR(e, 20e3 * 0.03e-3 / 0.073, 1e-6 * e);
  EXPECT_NEAR(a, 0.99 * c, 1e-6 * c);
  EXPECT_NEAR(b, 1.01 * e, 1e-6 * e);
  // A range in which M(r=5) has no admissible bridge at contact: exit 2 naming ustar_min.
  auto bad = cli(d, {"table", "export", s.id(), "--format", "yade", "--dir", dir, "--ustar-range", "0:0.5",
                     "--ustar-points", "3", "--distance-points", "3"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("ustar_min"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

// `bridge at` at distance 0 answers physical bridges (the solved d* is within rounding of 0, on
// either side).
TEST(TableRpc, ContactBridgesAtDistanceZeroArePhysical) {
  Daemon d;
  for (const char* r1 : {"0.0145mm", "0.02mm", "0.031mm"})
    for (const char* r2 : {"0.0211mm", "0.0333mm", "0.0435mm"}) {
      auto at = cli(d, {"-o", "json", "bridge", "at", "--r1", r1, "--r2", r2, "--suction", "20kPa", "--theta", "20",
                        "--distance", "0m"});
      ASSERT_EQ(at.exit_code, 0) << at.err;
      v1::Bridge bridge;
      ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(at.out, &bridge).ok()) << at.out;
      EXPECT_TRUE(bridge.physical()) << r1 << " " << r2 << ": " << at.out;
      EXPECT_GT(bridge.volume(), 0.0);
    }
}

}  // namespace
