// The one runner and the one result layout: core's writer (pendular-run) and the CLI's writer
// (pendular results, from the stored protobuf) give the same bytes; the result file refuses
// damage; tokens and listen addresses are checked.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "auth.h"
#include "experiment_spec.h"
#include "experiments/result_io.h"
#include "experiments/runner.h"
#include "result_layout.h"
#include "run_convert.h"
#include "slurm_executor.h"

namespace {

namespace ex = pendular::experiments;
namespace srv = pendular::server;
namespace cl = pendular::client;
namespace v1 = pendular::v1;

// Every field distinct, with awkward numbers: integral doubles, tiny and huge ones, a NaN.
ex::RunResult sample_result(const std::string& kind) {
  ex::RunResult r;
  r.kind = kind;
  r.summary.particles = 200;
  r.summary.porosity_initial = 0.1 + 0.2;  // 0.30000000000000004
  r.summary.peak_q_pa = 12345.0;
  r.summary.peak_p_pa = 1e-300;
  r.summary.phi_peak_deg = std::numeric_limits<double>::quiet_NaN();
  r.summary.steps = 9007199254740993LL;  // not a double
  r.summary.wall_s = 1.5;
  r.summary.unbalanced = 2.5e17;
  r.summary.converged = true;
  r.summary.completed = false;
  for (int i = 0; i < 3; ++i) {
    ex::SeriesRecord s;
    s.step = 100 * i + 1;
    s.axial_strain = 0.001 * i;
    s.p_pa = 20000.0 / 3.0 + i;
    s.q_pa = i == 1 ? std::numeric_limits<double>::infinity() : -0.0;
    s.menisci = 7 * i;
    s.suction_pa = 1000.0 * (i + 1);
    s.saturation = 1.0 / (i + 3);
    s.time_s = 1e-9 * i;
    s.unbalanced = 0.01 * i;
    r.series.push_back(s);
  }
  return r;
}

std::vector<v1::SeriesRow> rows_of(const v1::RunOutput& out) { return {out.series().begin(), out.series().end()}; }

TEST(ResultLayout, CoreAndCliWriteTheSameCsvAndJson) {
  for (const std::string kind : {"triaxial", "swcc", "isotropic"}) {
    const ex::RunResult r = sample_result(kind);
    v1::RunOutput out;
    srv::to_proto(r, &out);
    std::ostringstream cli_csv;
    cl::write_series_csv(cli_csv, kind, rows_of(out));
    EXPECT_EQ(ex::series_csv(r), cli_csv.str()) << kind;
    EXPECT_EQ(ex::result_json(r), cl::result_json(kind, out.summary(), rows_of(out))) << kind;
    EXPECT_EQ(ex::result_json(r, false), cl::result_json(kind, out.summary(), {}, false)) << kind;
    EXPECT_EQ(ex::series_columns(kind), cl::series_columns(kind)) << kind;
  }
}

TEST(ResultLayout, EveryProtoFieldIsAColumnAndAJsonField) {
  const auto cols = ex::series_columns("triaxial");
  const auto* d = v1::SeriesRow::descriptor();
  ASSERT_EQ(static_cast<int>(cols.size()), d->field_count());
  for (int i = 0; i < d->field_count(); ++i) EXPECT_EQ(cols[static_cast<std::size_t>(i)], d->field(i)->name());
  const std::string json = ex::result_json(sample_result("triaxial"), false);
  const auto* s = v1::ResultSummary::descriptor();
  for (int i = 0; i < s->field_count(); ++i)
    EXPECT_NE(json.find("\"" + s->field(i)->name() + "\":"), std::string::npos) << s->field(i)->name();
}

TEST(ResultLayout, NumbersRoundTripAndNonFiniteIsNullOrEmpty) {
  const ex::RunResult r = sample_result("triaxial");
  const std::string json = ex::result_json(r);
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
  EXPECT_NE(json.find("\"phi_peak_deg\":null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"steps\":9007199254740993"), std::string::npos) << json;
  std::string kind, why;
  v1::ResultSummary summary;
  std::vector<v1::SeriesRow> rows;
  ASSERT_TRUE(cl::parse_result_json(json, &kind, &summary, &rows, &why)) << why;
  EXPECT_EQ(kind, "triaxial");
  EXPECT_EQ(summary.porosity_initial(), 0.1 + 0.2) << "shortest round-trip form reads back exactly";
  EXPECT_EQ(summary.peak_p_pa(), 1e-300);
  EXPECT_EQ(summary.steps(), 9007199254740993LL);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].p_pa(), 20000.0 / 3.0 + 2);
  EXPECT_EQ(rows[1].q_pa(), 0) << "infinity was written as null";
  const std::string csv = ex::series_csv(r);
  EXPECT_EQ(csv.find("inf"), std::string::npos) << csv;
  EXPECT_FALSE(cl::parse_result_json("{\"series\": []}", &kind, &summary, &rows, &why));
  EXPECT_FALSE(cl::parse_result_json("not json", &kind, &summary, &rows, &why));
}

TEST(ResultFile, RoundTripsAndRefusesDamage) {
  v1::RunOutput out;
  srv::to_proto(sample_result("triaxial"), &out);
  out.set_job_id("j-1");
  const std::string bytes = srv::encode_run_output(out);
  v1::RunOutput back;
  std::string why;
  ASSERT_TRUE(srv::decode_run_output(bytes, &back, &why)) << why;
  EXPECT_EQ(back.SerializeAsString(), out.SerializeAsString());
  EXPECT_FALSE(srv::decode_run_output(bytes.substr(0, bytes.size() - 1), &back, &why));
  EXPECT_FALSE(srv::decode_run_output("", &back, &why));
  // One flipped bit in the payload's middle: the CRC-32 catches it.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  EXPECT_FALSE(srv::decode_run_output(flipped, &back, &why));
  EXPECT_FALSE(why.empty());
}

TEST(Runner, OneEntryPointForEveryProtocol) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(120);
  s.mutable_triaxial()->set_max_axial_strain(0.005);
  s = srv::with_defaults(s);
  ASSERT_FALSE(srv::validate(s, {}));
  ex::NullObserver obs;
  const v1::RunOutput tri = srv::run_spec(s, obs);
  EXPECT_EQ(tri.kind(), "triaxial");
  EXPECT_TRUE(tri.failure().empty()) << tri.failure();
  EXPECT_TRUE(tri.summary().completed());
  ASSERT_GE(tri.series_size(), 3);
  for (int i = 1; i < tri.series_size(); ++i) EXPECT_GT(tri.series(i).time_s(), tri.series(i - 1).time_s());
  EXPECT_EQ(tri.summary().loading_steps() + tri.summary().preparation_steps(), tri.summary().steps());

  v1::ExperimentSpec iso;
  iso.mutable_scene()->set_particles(120);
  iso.mutable_isotropic()->set_pressure_pa(10e3);
  iso = srv::with_defaults(iso);
  const v1::RunOutput i = srv::run_spec(iso, obs);
  EXPECT_EQ(i.kind(), "isotropic");
  EXPECT_EQ(i.summary().particles(), 120);
  EXPECT_NEAR(i.summary().p_pa(), 10e3, 0.02 * 10e3) << "within the servo's stress tolerance (1 %), with margin";
  EXPECT_EQ(i.series_size(), 0);
}

class TokenFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text, mode_t mode) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("pendular-tokens-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())))
                                 .string();
    std::ofstream(path) << text;
    ::chmod(path.c_str(), mode);
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }
  std::vector<std::string> paths_;
};

std::string load_error(const std::string& path) {
  try {
    srv::TokenTable::load(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_F(TokenFile, ReadsUsersAndAdmins) {
  auto t = srv::TokenTable::load(
      write("# comment\n\naaaaaaaaaaaaaaaaaaaa alice user\nbbbbbbbbbbbbbbbbbbbb root admin  # trailing\n", 0600));
  EXPECT_EQ(t->size(), 2u);
  ASSERT_TRUE(t->find("aaaaaaaaaaaaaaaaaaaa"));
  EXPECT_EQ(t->find("aaaaaaaaaaaaaaaaaaaa")->user, "alice");
  EXPECT_FALSE(t->find("aaaaaaaaaaaaaaaaaaaa")->admin);
  EXPECT_TRUE(t->find("bbbbbbbbbbbbbbbbbbbb")->admin);
  EXPECT_FALSE(t->find("cccccccccccccccccccc"));
  EXPECT_FALSE(t->find(""));
}

TEST_F(TokenFile, RefusesLooseModesAndBadLines) {
  const std::string good = "aaaaaaaaaaaaaaaaaaaa alice user\n";
  EXPECT_NE(load_error(write(good, 0644)).find("chmod 600"), std::string::npos);
  EXPECT_NE(load_error(write(good, 0640)).find("0640"), std::string::npos);
  EXPECT_NE(load_error(write("aaaaaaaaaaaaaaaaaaaa alice root\n", 0600)).find("role must be user or admin"),
            std::string::npos);
  EXPECT_NE(load_error(write("short alice user\n", 0600)).find("at least 16"), std::string::npos);
  EXPECT_NE(load_error(write("aaaaaaaaaaaaaaaaaaaa alice\n", 0600)).find("line 1"), std::string::npos);
  EXPECT_NE(load_error(write(good + good, 0600)).find("line 2"), std::string::npos);
  EXPECT_NE(load_error(write("# nothing\n", 0600)).find("no token"), std::string::npos);
  EXPECT_NE(load_error("/nonexistent/tokens").find("cannot be read"), std::string::npos);
  // The token itself never appears in an error.
  EXPECT_EQ(load_error(write("aaaaaaaaaaaaaaaaaaaa alice root\n", 0600)).find("aaaaaaaaaaaaaaaaaaaa"), std::string::npos);
}

TEST(Listen, LoopbackHosts) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "[::1]", "::1"}) EXPECT_TRUE(srv::is_loopback_host(h)) << h;
  for (const char* h : {"0.0.0.0", "[::]", "", "10.0.0.1", "127.0.0", "127.0.0.1.5", "127.256.0.1", "example.org",
                        "127.0.0.1x", "128.0.0.1"})
    EXPECT_FALSE(srv::is_loopback_host(h)) << h;
}

TEST(Caller, OwnersAndAdmins) {
  srv::Caller open;
  EXPECT_TRUE(open.may_access("anyone"));
  EXPECT_EQ(open.owner(), "");
  srv::Caller alice{true, {"alice", false}};
  EXPECT_TRUE(alice.may_access("alice"));
  EXPECT_FALSE(alice.may_access("bob"));
  EXPECT_FALSE(alice.may_access("")) << "a job from before --tokens belongs to no user: admins only";
  srv::Caller root{true, {"root", true}};
  EXPECT_TRUE(root.may_access("bob"));
  srv::Caller nobody{true, {}};
  EXPECT_FALSE(nobody.may_access("")) << "an unknown caller sees nothing";
}

}  // namespace

namespace {
TEST(SlurmTime, SbatchForms) {
  for (const char* t : {"60", "5:00", "1:00:00", "1-0", "2-12:30", "1-00:00:00", "UNLIMITED", "INFINITE"})
    EXPECT_TRUE(pendular::server::valid_slurm_time(t)) << t;
  for (const char* t : {"", "abc", "1h", "1:2:3:4", "-5", "1-", "1--2", "1:", ":5", "10 minutes", "1-2-3"})
    EXPECT_FALSE(pendular::server::valid_slurm_time(t)) << t;
}
}  // namespace
