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

ExportResult failed(std::string msg, std::string field = {}) {
  ExportResult r;
  r.error = std::move(msg);
  r.field = std::move(field);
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
         "pi_zz,admissible\n";
  for (int i = 0; i < t->ax_r.n; ++i)
    for (int j = 0; j < t->ax_u.n; ++j) {
      if (!t->column_built[t->col(i, j)]) continue;
      const double r = t->ax_r.value(i), u = t->ax_u.value(j);
      const double dr = std::exp(t->log_rupture[t->col(i, j)]);
      const bool in = detail::domain_contains(*t, r, u, 1e-9);
      for (int k = 0; k < t->ns; ++k) {
        const double s = (k == t->ns - 1) ? 1.0 : static_cast<double>(k) / (t->ns - 1);
        const detail::NodeValues& nv = t->values[t->node(i, j, k)];
        const BridgeValues v = detail::to_values(*t, nv, dr);
        out << g10(r) << ',' << g10(u) << ',' << g10(s) << ',' << g10(dr * (1 - s * s)) << ','
            << g10(dr) << ',' << (in ? 1 : 0) << ',' << g10(v.fstar) << ',' << g10(v.vstar) << ','
            << g10(v.delta1_rad * kDeg) << ',' << g10(v.delta2_rad * kDeg) << ','
            << g10(v.sstar) << ',' << g10(v.pi_rr) << ',' << g10(v.pi_zz) << ','
            << (v.delta1_rad <= t->delta1_max ? 1 : 0) << '\n';
      }
    }
  out.close();
  if (!out) return failed("write error on " + path);
  ExportResult res;
  res.ok = true;
  res.files.push_back(path);
  return res;
}

namespace {

// The smallest u* in [lo, 2e4] at which r has an admissible contact bridge (bisection; the
// admissible set is u* >= u*_c(r)), or -1 if none up to 2e4.
double contact_threshold(double r, double theta_rad, double lo) {
  auto ok = [&](double u) {
    const detail::Column c = detail::compute_column(r, theta_rad, u, {1.0});
    return c.ok && c.contact_admissible;
  };
  double a = std::max(lo, 1e-6), b = 2e4;
  if (ok(a)) return a;
  if (!ok(b)) return -1;
  for (int it = 0; it < 60; ++it) {
    const double m = std::sqrt(a * b);
    (ok(m) ? b : a) = m;
  }
  return b;
}

}  // namespace

std::pair<double, double> yade_default_ustar_range(const BridgeTable& table) {
  const double lo = table.ustar_min() * (1 - kYadeRangeMargin);
  const double hi = std::min(2e4, table.ustar_max() * (1 + kYadeRangeMargin));
  return {std::max(0.0, lo), hi};
}

ExportResult export_yade(const BridgeTable& table, const std::string& dir, double ustar_min,
                         double ustar_max, int n_ustar, int n_distances, int threads) {
  const detail::TableData* t = table.data();
  if (!t) return failed("the table is empty");
  if (!(ustar_min >= 0 && ustar_min < ustar_max && ustar_max <= 2e4))
    return failed("ustar range must satisfy 0 <= ustar_min < ustar_max <= 2e4, got [" +
                      g10(ustar_min) + ", " + g10(ustar_max) + "]",
                  "ustar_min");
  if (n_ustar < 2 || n_ustar > 2000)
    return failed("n_ustar must be in [2, 2000], got " + std::to_string(n_ustar), "n_ustar");
  if (n_distances < 2 || n_distances > 2000)
    return failed("n_distances must be in [2, 2000], got " + std::to_string(n_distances), "n_distances");
  if (auto e = make_dir(dir)) return failed(*e);
  std::vector<double> uc(static_cast<std::size_t>(n_ustar));
  for (int m = 0; m < n_ustar; ++m)
    uc[m] = (m == n_ustar - 1) ? ustar_max : ustar_min + (ustar_max - ustar_min) * m / (n_ustar - 1);
  const double top = t->delta1_max;

  ExportResult res;
  res.ustar_min = ustar_min;
  res.ustar_max = ustar_max;
  for (double r : yade_radius_ratios()) {
    // Rupture distance per suction (of the continued branch: admissible only if delta1_rupt <=
    // 90 deg - theta), then D* groups uniform in [0, max admissible d*_rupt).
    std::vector<detail::Column> rup(uc.size());
    detail::parallel_for(uc.size(), threads, [&](std::size_t m) {
      rup[m] = detail::compute_column(r, t->theta_rad, uc[m], {0.0});
    });
    double dmax = 0;
    for (std::size_t m = 0; m < uc.size(); ++m) {
      if (!rup[m].ok) return failed("no stable bridge at r = " + g10(r) + ", uc* = " + g10(uc[m]) + ": " + rup[m].error);
      if (rup[m].delta1_rupture_rad <= top) dmax = std::max(dmax, rup[m].dstar_rupture);
    }
    std::vector<double> dist(static_cast<std::size_t>(n_distances));
    for (int k = 0; k < n_distances; ++k) dist[k] = dmax * k / n_distances;
    // One column per suction with s = sqrt(1 - D/d*_rupt) for the groups below its rupture.
    std::vector<detail::Column> cols(uc.size());
    detail::parallel_for(uc.size(), threads, [&](std::size_t m) {
      std::vector<double> s;
      for (double d : dist)
        if (d < rup[m].dstar_rupture) s.push_back(std::sqrt(1 - d / rup[m].dstar_rupture));
      cols[m] = detail::compute_column(r, t->theta_rad, uc[m], s);
    });
    for (std::size_t m = 0; m < uc.size(); ++m)
      if (!cols[m].ok) return failed("export failed at r = " + g10(r) + ": " + cols[m].error);
    // Row k of suction m exists if D*_k < d*_rupt and the bridge there is admissible (delta1 <=
    // 90 deg - theta: at small uc* and large r the branch ends at d*_end > 0 before contact).
    std::vector<std::vector<int>> row_of(uc.size(), std::vector<int>(dist.size(), -1));
    for (std::size_t m = 0; m < uc.size(); ++m) {
      int q = 0;
      for (std::size_t k = 0; k < dist.size(); ++k)
        if (dist[k] < rup[m].dstar_rupture) {
          if (cols[m].values[static_cast<std::size_t>(q)][detail::kDelta1] <= top) row_of[m][k] = q;
          ++q;
        }
    }
    std::vector<int> rows(dist.size(), 0);
    for (std::size_t k = 0; k < dist.size(); ++k) {
      for (std::size_t m = 0; m < uc.size(); ++m) rows[k] += row_of[m][k] >= 0;
      if (rows[k] == 0) {
        // Yade's reader cannot take an empty group: an input fault (the suction range), said so.
        ExportResult e = failed("", "ustar_min");
        e.needed_ustar_min = contact_threshold(r, t->theta_rad, ustar_min);
        e.error = "no exported suction uc* in [" + g10(ustar_min) + ", " + g10(ustar_max) +
                  "] has an admissible bridge at D* = " + g10(dist[k]) + " for r = " + g10(r) +
                  " (Yade opens M(r=" + g10(r) + ") whatever the scene's radius ratio, and its reader "
                  "cannot take an empty group)";
        if (e.needed_ustar_min > 0)
          e.error += "; at theta = " + g10(t->spec.theta_deg) + " deg the contact bridge at r = " + g10(r) +
                     " is admissible (delta1 <= 90 - theta) from uc* = " + g10(e.needed_ustar_min) +
                     ": the range must start at or above it";
        return e;
      }
    }
    const std::string path = (std::filesystem::path(dir) / yade_file_name(r)).string();
    std::ofstream out(path);
    if (!out) return failed("cannot write " + path);
    out << g10(r) << '\n' << n_distances << '\n';
    for (std::size_t k = 0; k < dist.size(); ++k) {
      out << rows[k] << "\t0\t0\t0\t0\t0\t0\t0\n";
      for (std::size_t m = 0; m < uc.size(); ++m) {
        if (row_of[m][k] < 0) continue;
        const detail::NodeValues& v = cols[m].values[static_cast<std::size_t>(row_of[m][k])];
        out << g10(dist[k]) << '\t' << g10(uc[m]) << '\t' << g10(v[detail::kV]) << '\t'
            << g10(v[detail::kF]) << '\t' << g10(v[detail::kDelta1] * kDeg) << '\t'
            << g10(v[detail::kDelta2] * kDeg) << '\t' << g10(v[detail::kPiRR]) << '\t'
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
