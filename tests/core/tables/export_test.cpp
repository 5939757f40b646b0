#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bridge/branch.h"
#include "fixtures.h"

namespace pendular::tables {
namespace {

using test::scene_table;

std::filesystem::path temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("pendular_tables_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

std::vector<double> fields(const std::string& line, char sep) {
  std::vector<double> v;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, sep)) v.push_back(std::stod(f));
  return v;
}

TEST(YadeExport, FileNamesAreYades) {
  const std::vector<std::string> want{"M(r=1)", "M(r=1.1)", "M(r=1.25)", "M(r=1.5)", "M(r=1.75)",
                                      "M(r=2)", "M(r=3)",   "M(r=4)",    "M(r=5)",   "M(r=10)"};
  ASSERT_EQ(yade_radius_ratios().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_EQ(yade_file_name(yade_radius_ratios()[i]), want[i]);
}

TEST(YadeExport, LayoutAndValues) {
  const auto dir = temp_dir("yade");
  const int n_uc = 6, n_d = 5;
  const ExportResult res = export_yade(scene_table(), dir.string(), 0.0, 50.0, n_uc, n_d, 2);
  ASSERT_TRUE(res.ok) << res.error;
  ASSERT_EQ(res.files.size(), 10u);
  for (double r : yade_radius_ratios()) {
    std::ifstream in(dir / yade_file_name(r));
    ASSERT_TRUE(in) << yade_file_name(r);
    std::string line;
    std::getline(in, line);
    EXPECT_DOUBLE_EQ(std::stod(line), r);
    std::getline(in, line);
    ASSERT_EQ(std::stoi(line), n_d);
    double prev_d = -1;
    for (int g = 0; g < n_d; ++g) {
      ASSERT_TRUE(std::getline(in, line));
      const auto head = fields(line, '\t');
      ASSERT_EQ(head.size(), 8u) << line;
      const int n = static_cast<int>(head[0]);
      ASSERT_GE(n, 1);  // Yade's reader cannot take an empty group
      for (int c = 1; c < 8; ++c) EXPECT_EQ(head[c], 0.0);
      double prev_uc = -1, group_d = -1;
      std::vector<double> ucs;
      for (int k = 0; k < n; ++k) {
        ASSERT_TRUE(std::getline(in, line));
        const auto row = fields(line, '\t');
        ASSERT_EQ(row.size(), 8u) << line;
        if (k == 0) group_d = row[0];
        EXPECT_EQ(row[0], group_d);  // one D* per group
        EXPECT_GT(row[1], prev_uc);  // rows by increasing uc*
        prev_uc = row[1];
        ucs.push_back(row[1]);
        EXPECT_GT(row[2], 0.0);
        EXPECT_GT(row[3], 0.0);
        if (r > 1) {
          EXPECT_GT(row[4], row[5]);  // delta1 (small grain, degrees) > delta2 for r > 1
        } else {
          EXPECT_NEAR(row[4], row[5], 1e-6);
        }
        if (k == n / 2) {
          const auto ref = bridge::at_distance(r, 20, row[1], row[0]);
          ASSERT_EQ(ref.status, bridge::Status::ok);
          EXPECT_NEAR(row[2] / ref.bridge.vstar, 1, 1e-7);
          EXPECT_NEAR(row[3] / ref.bridge.fstar, 1, 1e-7);
          EXPECT_NEAR(row[4], ref.bridge.delta1_deg(), 1e-6);
          EXPECT_NEAR(row[6], ref.bridge.pi_rr, 1e-7 * ref.bridge.pi_rr);
          EXPECT_NEAR(row[7], ref.bridge.pi_zz, 1e-7 * ref.bridge.pi_zz);
        }
      }
      if (g == 0) {
        EXPECT_EQ(group_d, 0.0);  // first group is contact
      }
      EXPECT_GT(group_d, prev_d);           // groups by increasing D*
      prev_d = group_d;
      // A row is missing exactly where the solver has no stable bridge: beyond rupture, or
      // (u* = 0, large r) before the branch's end at delta1 = 90 - theta.
      for (int m = 0; m < n_uc; ++m) {
        const double uc = 50.0 * m / (n_uc - 1);
        const bool present = std::any_of(ucs.begin(), ucs.end(),
                                         [&](double x) { return std::abs(x - uc) < 1e-9; });
        const bool exists = bridge::at_distance(r, 20, uc, group_d).status == bridge::Status::ok;
        EXPECT_EQ(present, exists) << "r " << r << " uc " << uc << " D " << group_d;
        if (g == 0 && r <= 3) {
          EXPECT_TRUE(present);  // contact bridges exist at every suction for r <= 3
        }
      }
    }
    EXPECT_FALSE(std::getline(in, line) && !line.empty());
  }
  std::filesystem::remove_all(dir);
}

TEST(YadeExport, RejectsBadArguments) {
  const auto dir = temp_dir("yade_bad");
  EXPECT_FALSE(export_yade(scene_table(), dir.string(), 10, 5, 10).ok);
  EXPECT_FALSE(export_yade(scene_table(), dir.string(), 0, 5, 1).ok);
  EXPECT_FALSE(export_yade(scene_table(), dir.string(), 0, 3e4, 10).ok);
  EXPECT_FALSE(export_yade(BridgeTable(), dir.string(), 0, 5, 10).ok);
  std::filesystem::remove_all(dir);
}

TEST(CsvExport, OneRowPerNode) {
  const auto dir = temp_dir("csv");
  const ExportResult res = export_csv(scene_table(), dir.string());
  ASSERT_TRUE(res.ok) << res.error;
  std::ifstream in(res.files.at(0));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("r,ustar,s,dstar,dstar_rupture,in_domain,fstar,vstar", 0), 0u) << line;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(fields(line, ',').size(), 13u);
  }
  EXPECT_EQ(rows, scene_table().nodes());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pendular::tables
