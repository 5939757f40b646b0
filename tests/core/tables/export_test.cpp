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

// Yade gives V = F = 0 past its files' last uc* row: the default range must contain the scene's
// whole u* range with a margin, whatever digits the files print, and the result says what it holds.
TEST(YadeExport, DefaultRangeHasAMarginAndIsStated) {
  const BridgeTable& t = scene_table();
  const auto [lo, hi] = yade_default_ustar_range(t);
  EXPECT_NEAR(lo, t.ustar_min() * (1 - kYadeRangeMargin), 1e-12 * lo);
  EXPECT_NEAR(hi, t.ustar_max() * (1 + kYadeRangeMargin), 1e-12 * hi);
  const auto dir = temp_dir("yade_margin");
  const ExportResult res = export_yade(t, dir.string(), lo, hi, 5, 3, 2);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_EQ(res.ustar_min, lo);
  EXPECT_EQ(res.ustar_max, hi);
  // Every file's uc* rows at contact span the range: the scene's extreme pairs (u* = u_c Rmin /
  // gamma and u_c Rmax / gamma) lie strictly inside, by more than the printed precision.
  for (double r : {1.0, 3.0}) {
    std::ifstream in(dir / yade_file_name(r));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::getline(in, line);
    const int n = static_cast<int>(fields(line, '\t')[0]);
    std::vector<double> uc;
    for (int k = 0; k < n; ++k) {
      std::getline(in, line);
      uc.push_back(fields(line, '\t')[1]);
    }
    ASSERT_EQ(uc.size(), 5u) << r;
    EXPECT_LT(uc.front(), t.ustar_min() * (1 - 0.5 * kYadeRangeMargin));
    EXPECT_GT(uc.back(), t.ustar_max() * (1 + 0.5 * kYadeRangeMargin));
  }
  std::filesystem::remove_all(dir);
}

// A suction range where a file would have an empty group (here M(r=5), the first file whose
// ratio has no admissible bridge at contact at any exported suction) is an argument fault naming
// ustar_min and the u* it needs, not a failed export.
TEST(YadeExport, EmptyGroupIsAnArgumentFaultNamingTheNeededRange) {
  const auto dir = temp_dir("yade_empty");
  const ExportResult res = export_yade(scene_table(), dir.string(), 0.0, 0.5, 4, 3, 2);
  ASSERT_FALSE(res.ok);
  EXPECT_EQ(res.field, "ustar_min");
  EXPECT_NE(res.error.find("r = 5 "), std::string::npos) << res.error;
  ASSERT_GT(res.needed_ustar_min, 0.5);
  // The threshold is the solver's: a contact bridge at r = 5 just above it, none just below.
  EXPECT_EQ(bridge::contact(5, 20, res.needed_ustar_min * 1.001).status, bridge::Status::ok);
  EXPECT_EQ(bridge::contact(5, 20, res.needed_ustar_min * 0.999).status, bridge::Status::no_bridge);
  EXPECT_EQ(bridge::contact(4, 20, 0.5).status, bridge::Status::ok);  // the files before it had rows
  // From there on the export works.
  const ExportResult ok = export_yade(scene_table(), dir.string(), res.needed_ustar_min * 1.001, 50.0, 4, 3, 2);
  EXPECT_TRUE(ok.ok) << ok.error;
  std::filesystem::remove_all(dir);
}

TEST(YadeExport, RejectsBadArguments) {
  const auto dir = temp_dir("yade_bad");
  EXPECT_EQ(export_yade(scene_table(), dir.string(), 10, 5, 10).field, "ustar_min");
  EXPECT_EQ(export_yade(scene_table(), dir.string(), 0, 5, 1).field, "n_ustar");
  EXPECT_EQ(export_yade(scene_table(), dir.string(), 0, 3e4, 10).field, "ustar_min");
  EXPECT_EQ(export_yade(scene_table(), dir.string(), 0, 5, 10, 1).field, "n_distances");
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
  EXPECT_EQ(line, "r,ustar,s,dstar,dstar_rupture,in_domain,fstar,vstar,delta1_deg,delta2_deg,sstar,pi_rr,pi_zz,"
                  "admissible");
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    const auto f = fields(line, ',');
    ASSERT_EQ(f.size(), 14u);
    // A node is admissible exactly when its delta1 is at most 90 - theta (the paper's scene has
    // continued nodes only at its unreachable margin, if any).
    EXPECT_EQ(f[13] == 1.0, f[8] <= 70.0 + 1e-6) << line;
  }
  EXPECT_EQ(rows, scene_table().nodes());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pendular::tables
