// One result layout: the same dry triaxial run by pendular-run (--out), by `pendular-run job` and
// by the daemon gives the same triaxial.csv bytes (the engine's sums do not depend on who runs it)
// and the same JSON fields; `pendular plot` draws a pendular-run directory.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::pendular_run_path;
using pendular::testing::run;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> keys(const nlohmann::json& o) {
  std::vector<std::string> k;
  for (const auto& [key, v] : o.items()) k.push_back(key);
  return k;
}

TEST(Layout, PendularRunAndTheDaemonWriteTheSameColumnsAndFields) {
  char tmpl[] = "/tmp/pendular-layout-XXXXXX";
  ASSERT_TRUE(::mkdtemp(tmpl));
  const std::string dir = tmpl;
  auto pr = run({pendular_run_path(), "triaxial", "--particles", "200", "--max-strain", "0.02", "--seed", "3",
                 "--out", dir + "/run"});
  ASSERT_EQ(pr.exit_code, 0) << pr.err;
  const auto stdout_doc = nlohmann::json::parse(pr.out);
  EXPECT_EQ(stdout_doc["kind"], "triaxial");
  const std::string run_csv = slurp(dir + "/run/triaxial.csv");
  const auto run_json = nlohmann::json::parse(slurp(dir + "/run/result.json"));
  EXPECT_EQ(run_json["summary"], stdout_doc["summary"]);

  // The same spec as a file, through `pendular-run job` (what a Slurm node runs).
  std::ofstream(dir + "/spec.json")
      << R"({"scene": {"particles": 200, "seed": 3}, "triaxial": {"confining_pa": 20000, "max_axial_strain": 0.02}})";
  auto job = run({pendular_run_path(), "job", "--spec", dir + "/spec.json", "--result", dir + "/result.pb", "--out",
                  dir + "/job"});
  ASSERT_EQ(job.exit_code, 0) << job.err;
  EXPECT_EQ(slurp(dir + "/job/triaxial.csv"), run_csv);

  // The same through the daemon.
  Daemon d;
  auto sub = run({pendular_path(), "--server", d.address(), "submit", "triaxial", "-f", dir + "/spec.json"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  const std::string id = sub.out.substr(sub.out.find("j-"), 14);
  for (int i = 0; i < 600; ++i) {
    auto st = run({pendular_path(), "--server", d.address(), "-o", "json", "status", id});
    if (st.out.find("\"succeeded\"") != std::string::npos) break;
    ASSERT_EQ(st.out.find("\"failed\""), std::string::npos) << st.out;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  auto csv = run({pendular_path(), "--server", d.address(), "-o", "csv", "results", id});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out, run_csv) << "the same columns and the same numbers";
  auto js = run({pendular_path(), "--server", d.address(), "-o", "json", "results", id});
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const auto daemon_json = nlohmann::json::parse(js.out);
  EXPECT_EQ(keys(daemon_json), keys(run_json));
  EXPECT_EQ(keys(daemon_json["summary"]), keys(run_json["summary"]));
  EXPECT_EQ(daemon_json["series"], run_json["series"]);
  EXPECT_EQ(daemon_json["summary"]["peak_q_pa"], run_json["summary"]["peak_q_pa"]);
  EXPECT_EQ(js.out.find("nan"), std::string::npos);

  // `pendular plot` takes the pendular-run directory (no daemon needed) as it takes a job id.
  auto plot = run({pendular_path(), "plot", dir + "/run", "--out", dir + "/run.png"});
  EXPECT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_GT(std::filesystem::file_size(dir + "/run.png"), 1000u);
  auto not_a_run = run({pendular_path(), "plot", dir, "--out", dir + "/x.png"});
  EXPECT_EQ(not_a_run.exit_code, 2) << "a directory without result.json: " << not_a_run.err;
  std::filesystem::remove_all(dir);
}

// A named preparation means the same sample in pendular-run and through the daemon (one mapping,
// core's), and it is the compaction friction it names: --preparation dense is --compaction-friction 0.
TEST(Layout, APreparationPresetIsTheSameSampleInBothProgramsAndItsFriction) {
  char tmpl[] = "/tmp/pendular-layout-XXXXXX";
  ASSERT_TRUE(::mkdtemp(tmpl));
  const std::string dir = tmpl;
  const std::vector<std::string> base = {pendular_run_path(), "triaxial", "--particles", "200", "--max-strain", "0.01",
                                         "--seed", "3"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    a.insert(a.end(), {"--out", dir + "/" + out});
    return run(a);
  };
  auto dense = with({"--preparation", "dense"}, "dense");
  ASSERT_EQ(dense.exit_code, 0) << dense.err;
  auto zero = with({"--compaction-friction", "0"}, "zero");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  const std::string dense_csv = slurp(dir + "/dense/triaxial.csv");
  EXPECT_EQ(slurp(dir + "/zero/triaxial.csv"), dense_csv);
  auto loose = with({"--preparation", "loose"}, "loose");
  ASSERT_EQ(loose.exit_code, 0) << loose.err;
  EXPECT_NE(slurp(dir + "/loose/triaxial.csv"), dense_csv) << "another preset is another sample";

  Daemon d;
  auto sub = run({pendular_path(), "--server", d.address(), "submit", "triaxial", "--particles", "200", "--seed", "3",
                  "--max-strain", "0.01", "--preparation", "dense"});
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  const std::string id = sub.out.substr(sub.out.find("j-"), 14);
  for (int i = 0; i < 600; ++i) {
    auto st = run({pendular_path(), "--server", d.address(), "-o", "json", "status", id});
    if (st.out.find("\"succeeded\"") != std::string::npos) break;
    ASSERT_EQ(st.out.find("\"failed\""), std::string::npos) << st.out;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  auto csv = run({pendular_path(), "--server", d.address(), "-o", "csv", "results", id});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out, dense_csv);

  // Bad input: exit 2 and one line naming the flag.
  auto unknown = with({"--preparation", "fluffy"}, "x");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--preparation"), std::string::npos) << unknown.err;
  auto both = with({"--preparation", "dense", "--compaction-friction", "3"}, "x");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--compaction-friction"), std::string::npos) << both.err;
  auto cli_both = run({pendular_path(), "--server", d.address(), "submit", "triaxial", "--preparation", "paper",
                       "--compaction-friction", "3"});
  EXPECT_EQ(cli_both.exit_code, 2) << cli_both.err;
  std::filesystem::remove_all(dir);
}

TEST(Layout, JobRefusesABadSpecWithExit2AndSaysSoInTheResultFile) {
  char tmpl[] = "/tmp/pendular-layout-XXXXXX";
  ASSERT_TRUE(::mkdtemp(tmpl));
  const std::string dir = tmpl;
  std::ofstream(dir + "/spec.json") << R"({"scene": {"particles": 200}, "triaxial": {"max_axial_strain": 7}})";
  auto r = run({pendular_run_path(), "job", "--spec", dir + "/spec.json", "--result", dir + "/result.pb"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("triaxial.max_axial_strain"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/result.pb")) << "the daemon learns why from the result file";
  std::ofstream(dir + "/bad.json") << "{not json";
  auto bad = run({pendular_run_path(), "job", "--spec", dir + "/bad.json"});
  EXPECT_EQ(bad.exit_code, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
