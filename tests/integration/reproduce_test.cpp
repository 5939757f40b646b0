// `pendular reproduce` through a real daemon: a tiny study (60 particles, 1 % strain: seconds per
// job, no physics asserted) writes its report with every asked item, and a rerun reuses its jobs.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "pendular/v1/experiments.grpc.pb.h"
#include "process.h"

namespace {

using pendular::testing::Daemon;
using pendular::testing::pendular_path;
using pendular::testing::run;
namespace v1 = pendular::v1;

std::vector<v1::Job> jobs_of(const Daemon& d) {
  auto stub = v1::ExperimentService::NewStub(grpc::CreateChannel(d.address(), grpc::InsecureChannelCredentials()));
  v1::ListJobsRequest req;
  req.set_page_size(1000);
  v1::ListJobsResponse resp;
  grpc::ClientContext c;
  EXPECT_TRUE(stub->ListJobs(&c, req, &resp).ok());
  return {resp.jobs().begin(), resp.jobs().end()};
}

int jobs_in_store(const Daemon& d) { return static_cast<int>(jobs_of(d).size()); }

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Reproduce, WritesTheReportAndARerunReusesItsJobs) {
  Daemon d;
  const std::string dir = d.data_dir() + "/study";
  const std::vector<std::string> cmd = {pendular_path(), "--server", d.address(), "reproduce", "--out", dir,
                                        "--particles", "60", "--max-strain", "0.01", "--only", "phi,table2,fig12,fig13"};
  auto first = run(cmd);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const int jobs = jobs_in_store(d);
  EXPECT_EQ(jobs, 2 + 4 * 9 * 2 + 9 * 2)
      << "dry pair at sigma3 = 10, 20 kPa; theta x suctions x sigma3; Fig. 12's contacts-only suctions x sigma3";
  const auto report = nlohmann::json::parse(read(dir + "/report.json"));
  EXPECT_EQ(report["particles"], 60);
  ASSERT_TRUE(report["phi_dry_deg"].is_number()) << report.dump();
  ASSERT_TRUE(report["wall_s"].is_number());
  for (const char* suction : {"20000", "300000"})
    for (const char* theta : {"0", "20", "40", "60"}) {
      ASSERT_TRUE(report["table2"][suction][theta].is_number()) << suction << " " << theta;
      EXPECT_GT(report["table2"][suction][theta].get<double>(), 0.0);
    }
  // Sr falls with theta at each suction (more wetting, more liquid), as in the paper's Table 2.
  EXPECT_GT(report["table2"]["20000"]["0"].get<double>(), report["table2"]["20000"]["60"].get<double>());
  // The wet fits' phi, by theta and suction: a number where the fit exists (both sigma3 ran), in (0, 90).
  int wet_phis = 0;
  for (const char* theta : {"0", "20", "40", "60"})
    for (const auto& [suction, phi] : report["phi_wet_deg"][theta].items()) {
      if (phi.is_null()) continue;
      ++wet_phis;
      EXPECT_GT(phi.get<double>(), 0.0) << theta << " " << suction;
      EXPECT_LT(phi.get<double>(), 90.0) << theta << " " << suction;
    }
  EXPECT_GT(wet_phis, 0) << report["phi_wet_deg"].dump();
  // Fig. 12, point by point: both cohesions at each of the nine suctions, the stretched one as in
  // cohesion_pa's theta = 0 row.
  ASSERT_EQ(report["fig12"].size(), 9u) << report["fig12"].dump();
  for (const auto& [suction, row] : report["fig12"].items()) {
    EXPECT_TRUE(row["contacts_only_pa"].is_number()) << suction;
    EXPECT_EQ(row["stretched_pa"], report["cohesion_pa"]["0"][suction]) << suction;
  }
  // Where the time goes: every job of each submission counted, with its own wall time.
  EXPECT_EQ(report["time_by_submission"]["dry"]["jobs"], 2);
  EXPECT_EQ(report["time_by_submission"]["wet"]["jobs"], 72);
  EXPECT_EQ(report["time_by_submission"]["contacts_only"]["jobs"], 18);
  EXPECT_GT(report["time_by_submission"]["wet"]["job_seconds"].get<double>(), 0.0);
  EXPECT_LE(report["time_by_submission"]["wet"]["max_s"].get<double>(), report["wall_s"].get<double>())
      << "no job outlasts the command that waited for it";
  const std::string md = read(dir + "/report.md");
  for (const char* part : {"Dry friction angle", "30.1", "Table 2", "3.76", "Friction angle of the wet fits",
                           "Fig. 12: stretched menisci kept", "Where the time goes", "Figures"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
  for (const char* ext : {".png", ".svg"})
    EXPECT_GT(std::filesystem::file_size(dir + "/fig13_theta_20kPa" + ext), 1000u) << ext;

  // Resumable: the same command makes no new job and reports the same numbers.
  auto again = run(cmd);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(jobs_in_store(d), jobs);
  const auto report2 = nlohmann::json::parse(read(dir + "/report.json"));
  EXPECT_EQ(report2["table2"], report["table2"]);
  EXPECT_EQ(report2["phi_dry_deg"], report["phi_dry_deg"]);

  // Table 2 asked alone: its eight starts (theta x 20, 300 kPa at sigma3 = 20 kPa, loaded to 0.1 %),
  // not the wet campaign; their starting states are the wet campaign's, bit for bit.
  const std::string dir2 = d.data_dir() + "/study-table2";
  auto t2 = run({pendular_path(), "--server", d.address(), "reproduce", "--out", dir2, "--particles", "60",
                 "--max-strain", "0.01", "--only", "table2"});
  ASSERT_EQ(t2.exit_code, 0) << t2.err;
  EXPECT_EQ(jobs_in_store(d), jobs + 8);
  const auto report3 = nlohmann::json::parse(read(dir2 + "/report.json"));
  EXPECT_EQ(report3["table2"], report["table2"]);
  EXPECT_TRUE(report3["campaigns"]["wet"].get<std::string>().empty());

  auto bad = run({pendular_path(), "--server", d.address(), "reproduce", "--out", dir, "--only", "fig99"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("fig99"), std::string::npos) << bad.err;
}

// Figs. 9 and 16: Section 3.2's pseudo-wetting path (menisci at contacts only, suction falling) and
// pseudo-drying path (every admissible distance, suction rising) per theta, tabulated point by point.
TEST(Reproduce, SuctionPathsAreThePapersPseudoWettingAndDrying) {
  Daemon d;
  const std::string dir = d.data_dir() + "/swcc";
  auto r = run({pendular_path(), "--server", d.address(), "reproduce", "--out", dir, "--particles", "60", "--only", "fig9"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(jobs_in_store(d), 8) << "wetting and drying for each of four theta";

  int wetting = 0, drying = 0;
  for (const auto& j : jobs_of(d)) {
    const auto& path = j.spec().swcc().suctions_pa();
    ASSERT_EQ(path.size(), 9) << j.id();
    if (j.spec().fluid().menisci() == "contacts_only") {
      ++wetting;
      EXPECT_GT(path[0], path[8]) << "the wetting path starts dry: " << j.id();
    } else {
      EXPECT_EQ(j.spec().fluid().menisci(), "all_admissible") << j.id();
      ++drying;
      EXPECT_LT(path[0], path[8]) << "the drying path starts wet: " << j.id();
    }
  }
  EXPECT_EQ(wetting, 4);
  EXPECT_EQ(drying, 4);

  const auto report = nlohmann::json::parse(read(dir + "/report.json"));
  for (const char* theta : {"0", "20", "40", "60"})
    for (const char* kind : {"wetting", "drying"}) {
      const auto& points = report["swcc"][theta][kind];
      ASSERT_EQ(points.size(), 9u) << theta << " " << kind << ": " << report["swcc"].dump();
      for (const auto& [suction, p] : points.items()) {
        EXPECT_GT(p["sr_percent"].get<double>(), 0.0) << theta << " " << kind << " " << suction;
        // Eq. 18: p_cap = tr(sigma_cap)/3 = p_chi + p_gamma, each bridge's to 1e-12 relative
        // (MeniscusStress.TraceMatchesEq18); the sums are of one sign, so 1e-11 is a margin of 10.
        EXPECT_NEAR(p["p_cap_pa"].get<double>(), p["p_chi_pa"].get<double>() + p["p_gamma_pa"].get<double>(),
                    1e-11 * std::abs(p["p_cap_pa"].get<double>()));
      }
    }
  // The drying path's bridges are a superset of the wetting path's on the same packing (every
  // contact holds one on both): it holds at least as much water at every suction.
  for (const char* theta : {"0", "20", "40", "60"})
    for (const auto& [suction, p] : report["swcc"][theta]["drying"].items())
      EXPECT_GE(p["sr_percent"].get<double>(), report["swcc"][theta]["wetting"][suction]["sr_percent"].get<double>())
          << theta << " " << suction;
  const std::string md = read(dir + "/report.md");
  for (const char* part : {"Figs. 9 and 16", "Fig. 16, the drying paths", "At equal S_r"})
    EXPECT_NE(md.find(part), std::string::npos) << part;
}

}  // namespace
