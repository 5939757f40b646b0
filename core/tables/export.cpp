#include "tables/export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tables/column.h"
#include "tables/parallel.h"
#include "tables/table_data.h"

namespace pendular::tables {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string g10(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

ExportResult failed(std::string msg) {
  ExportResult r;
  r.error = std::move(msg);
  return r;
}

std::optional<std::string> make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    return "cannot create directory " + dir + (ec ? ": " + ec.message() : "");
  return std::nullopt;
}

}  // namespace

const std::vector<double>& yade_radius_ratios() {
  static const std::vector<double> r{1, 1.1, 1.25, 1.5, 1.75, 2, 3, 4, 5, 10};
  return r;
}

// Shortest decimal form, as Yade's hard-coded names (and Octave's num2str) write them.
std::string yade_file_name(double r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", r);
  return std::string("M(r=") + buf + ")";
}

ExportResult export_csv(const BridgeTable& table, const std::string& dir) {
  const detail::TableData* t = table.data();
  if (!t) return failed("the table is empty");
  if (auto e = make_dir(dir)) return failed(*e);
  const std::string path = (std::filesystem::path(dir) / "bridge_table.csv").string();
  std::ofstream out(path);
  if (!out) return failed("cannot write " + path);
  out << "r,ustar,s,dstar,dstar_rupture,in_domain,fstar,vstar,delta1_deg,delta2_deg,sstar,pi_rr,"
         "pi_zz\n";
  for (int i = 0; i < t->ax_r.n; ++i)
    for (int j = 0; j < t->ax_u.n; ++j) {
      if (!t->column_built[t->col(i, j)]) continue;
      const double r = t->ax_r.value(i), u = t->ax_u.value(j);
      const double dr = std::exp(t->log_rupture[t->col(i, j)]);
      const bool in = detail::domain_contains(*t, r, u, 1e-9);
      for (int k = 0; k < t->ns; ++k) {
        const double s = (k == t->ns - 1) ? 1.0 : static_cast<double>(k) / (t->ns - 1);
        detail::NodeValues nv = t->values[t->node(i, j, k)];
        for (int o = 0; o < detail::kOutputs; ++o) nv[o] = detail::interpolated_of_stored(*t, o, nv[o]);
        const BridgeValues v = detail::to_values(*t, nv, dr);
        out << g10(r) << ',' << g10(u) << ',' << g10(s) << ',' << g10(dr * (1 - s * s)) << ','
            << g10(dr) << ',' << (in ? 1 : 0) << ',' << g10(v.fstar) << ',' << g10(v.vstar) << ','
            << g10(v.delta1_rad * kDeg) << ',' << g10(v.delta2_rad * kDeg) << ','
            << g10(v.sstar) << ',' << g10(v.pi_rr) << ',' << g10(v.pi_zz) << '\n';
      }
    }
  out.close();
  if (!out) return failed("write error on " + path);
  ExportResult res;
  res.ok = true;
  res.files.push_back(path);
  return res;
}

ExportResult export_yade(const BridgeTable& table, const std::string& dir, double ustar_min,
                         double ustar_max, int n_ustar, int n_distances, int threads) {
  const detail::TableData* t = table.data();
  if (!t) return failed("the table is empty");
  if (!(ustar_min >= 0 && ustar_min < ustar_max && ustar_max <= 2e4))
    return failed("ustar range must satisfy 0 <= ustar_min < ustar_max <= 2e4, got [" +
                  g10(ustar_min) + ", " + g10(ustar_max) + "]");
  if (n_ustar < 2 || n_ustar > 2000) return failed("n_ustar must be in [2, 2000], got " + std::to_string(n_ustar));
  if (n_distances < 2 || n_distances > 2000)
    return failed("n_distances must be in [2, 2000], got " + std::to_string(n_distances));
  if (auto e = make_dir(dir)) return failed(*e);
  std::vector<double> uc(static_cast<std::size_t>(n_ustar));
  for (int m = 0; m < n_ustar; ++m)
    uc[m] = (m == n_ustar - 1) ? ustar_max : ustar_min + (ustar_max - ustar_min) * m / (n_ustar - 1);

  ExportResult res;
  for (double r : yade_radius_ratios()) {
    // Rupture distance per suction, then D* groups uniform in [0, max d*_rupt): every group keeps
    // at least one row (Yade's reader cannot take an empty group).
    std::vector<detail::Column> rup(uc.size());
    detail::parallel_for(uc.size(), threads, [&](std::size_t m) {
      rup[m] = detail::compute_column(r, t->theta_rad, uc[m], {0.0}, true);
    });
    double dmax = 0;
    for (std::size_t m = 0; m < uc.size(); ++m) {
      if (!rup[m].ok) return failed("no stable bridge at r = " + g10(r) + ", uc* = " + g10(uc[m]) + ": " + rup[m].error);
      dmax = std::max(dmax, rup[m].dstar_rupture);
    }
    std::vector<double> dist(static_cast<std::size_t>(n_distances));
    for (int k = 0; k < n_distances; ++k) dist[k] = dmax * k / n_distances;
    // One column per suction with s = sqrt(1 - D/d*_rupt) for the groups below its rupture.
    std::vector<detail::Column> cols(uc.size());
    detail::parallel_for(uc.size(), threads, [&](std::size_t m) {
      std::vector<double> s;
      for (double d : dist)
        if (d < rup[m].dstar_rupture) s.push_back(std::sqrt(1 - d / rup[m].dstar_rupture));
      cols[m] = detail::compute_column(r, t->theta_rad, uc[m], s, true);
    });
    for (std::size_t m = 0; m < uc.size(); ++m)
      if (!cols[m].ok) return failed("export failed at r = " + g10(r) + ": " + cols[m].error);
    const std::string path = (std::filesystem::path(dir) / yade_file_name(r)).string();
    std::ofstream out(path);
    if (!out) return failed("cannot write " + path);
    // Row k of suction m exists if D*_k < d*_rupt and the branch reaches D*_k (it may end at
    // d*_min > 0 at small u*, large r: no bridge with delta1 <= 90 - theta there).
    std::vector<std::vector<int>> row_of(uc.size(), std::vector<int>(dist.size(), -1));
    for (std::size_t m = 0; m < uc.size(); ++m) {
      int q = 0;
      for (std::size_t k = 0; k < dist.size(); ++k)
        if (dist[k] < rup[m].dstar_rupture) {
          if (cols[m].present[static_cast<std::size_t>(q)]) row_of[m][k] = q;
          ++q;
        }
    }
    std::vector<int> rows(dist.size(), 0);
    for (std::size_t k = 0; k < dist.size(); ++k) {
      for (std::size_t m = 0; m < uc.size(); ++m) rows[k] += row_of[m][k] >= 0;
      if (rows[k] == 0)
        return failed("no exported suction has a bridge at D* = " + g10(dist[k]) + " for r = " +
                      g10(r) + " (Yade cannot read an empty group): raise ustar_min");
    }
    out << g10(r) << '\n' << n_distances << '\n';
    for (std::size_t k = 0; k < dist.size(); ++k) {
      out << rows[k] << "\t0\t0\t0\t0\t0\t0\t0\n";
      for (std::size_t m = 0; m < uc.size(); ++m) {
        if (row_of[m][k] < 0) continue;
        const detail::NodeValues& v = cols[m].values[static_cast<std::size_t>(row_of[m][k])];
        out << g10(dist[k]) << '\t' << g10(uc[m]) << '\t' << g10(std::exp(v[detail::kLogV]))
            << '\t' << g10(std::exp(v[detail::kLogF])) << '\t' << g10(v[detail::kDelta1] * kDeg)
            << '\t' << g10(v[detail::kDelta2] * kDeg) << '\t' << g10(v[detail::kPiRR]) << '\t'
            << g10(v[detail::kPiZZ]) << '\n';
      }
    }
    out.close();
    if (!out) return failed("write error on " + path);
    res.files.push_back(path);
  }
  res.ok = true;
  return res;
}

}  // namespace pendular::tables
