// Export of a table's scene to plain CSV and to Yade's capillary files (Law2_ScGeom_CapillaryPhys_
// Capillarity reads M(r=1) ... M(r=10)).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tables/bridge_table.h"

namespace pendular::tables {

struct ExportResult {
  bool ok = false;
  std::string error;               // set when !ok (I/O failure or invalid argument)
  // When !ok because of an argument (not an I/O fault): the argument's name (ustar_min,
  // n_ustar, n_distances); empty otherwise.
  std::string field;
  // An empty Yade group (field ustar_min): the smallest u* from which the failing ratio's
  // contact bridge is admissible, or -1 if none up to 2e4.
  double needed_ustar_min = -1;
  std::vector<std::string> files;  // paths written
  double ustar_min = 0, ustar_max = 0;  // yade: the suctions exported (the files' uc* range)
};

// One CSV (dir/bridge_table.csv) with every table node: r, ustar, s, dstar, dstar_rupture,
// in_domain, fstar, vstar, delta1_deg, delta2_deg, sstar, pi_rr, pi_zz, admissible (0: a node of
// the branch continued past delta1 = 90 deg - theta, interpolation support, not a bridge; see
// column.h). dir is created if needed.
ExportResult export_csv(const BridgeTable& table, const std::string& dir);

// Yade's ten files M(r=1), M(r=1.1), M(r=1.25), M(r=1.5), M(r=1.75), M(r=2), M(r=3), M(r=4),
// M(r=5), M(r=10) in dir, at the table's contact angle, for n_ustar suctions uniform in
// [ustar_min, ustar_max] (0 <= ustar_min < ustar_max <= 2e4, 2 <= n_ustar <= 2000). Values come
// from direct solves (not the table's nodes), so any r and suction range can be exported.
// Layout per file: line 1 r; line 2 number of distance groups; each group a line
// "n 0 0 0 0 0 0 0" then n rows "D* uc* V* F* delta1 delta2 nn11* nn33*" (tab-separated, angles
// in degrees, delta1 on the small grain), rows by increasing uc*, groups by increasing D*, first
// group D* = 0; a row exists only where the solver has an admissible stable bridge: D* <
// d*_rupt(uc*) and delta1 <= 90 deg - theta (at small uc* and large r the branch reaches that
// end at a distance before contact: no rows below it). Yade gives V = F = 0 beyond its files'
// last uc* row, so a scene's files must extend past u_c Rmax / gamma: yade_default_ustar_range.
// n_distances distance groups per file (2 <= n_distances <= 2000), D* uniform from 0 to the
// largest admissible d*_rupt among the exported suctions (excluded, so every group has a row:
// Yade's reader cannot take an empty group; an export where a group would still be empty fails
// with field "ustar_min" and needed_ustar_min set).
// `threads` solver threads (<= 0: hardware count).
ExportResult export_yade(const BridgeTable& table, const std::string& dir, double ustar_min,
                         double ustar_max, int n_ustar, int n_distances = 100, int threads = 1);

// The default suctions of a table's Yade export: its u* range widened by kYadeRangeMargin on each
// side (clamped to [0, 2e4]), so that the largest (and smallest) pair of the scene lies strictly
// inside the files' uc* rows whatever the printed digits.
inline constexpr double kYadeRangeMargin = 0.01;
std::pair<double, double> yade_default_ustar_range(const BridgeTable& table);

// The ten radius ratios Yade opens, and their file names ("M(r=1)", "M(r=1.1)", ...).
const std::vector<double>& yade_radius_ratios();
std::string yade_file_name(double r);

}  // namespace pendular::tables
