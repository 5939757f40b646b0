#include "commands_reproduce.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include <unistd.h>

#include "gnuplot.h"
#include "job_calls.h"
#include "plot.h"
#include "plot_wet.h"
#include "units.h"

namespace pendular::client {

namespace v1 = pendular::v1;

namespace {

// ---- The paper's study and its numbers (Duriez & Wan) ----

constexpr double kPaperDryPhiDeg = 30.1;  // Section 3.2: dry samples, 30.1 +- 0.3 deg
// Table 2: initial degree of saturation (%) of the triaxial loadings at sigma3 = 20 kPa.
struct PaperSr {
  double suction_pa, theta_deg, sr_percent;
};
constexpr PaperSr kPaperTable2[] = {{20e3, 0, 3.76},    {20e3, 20, 3.03},    {20e3, 40, 1.59},    {20e3, 60, 0.44},
                                    {300e3, 0, 0.046},  {300e3, 20, 0.040},  {300e3, 40, 0.025},  {300e3, 60, 0.009}};
const std::vector<double> kThetasDeg = {0, 20, 40, 60};
// Fig. 10's suctions, 1 kPa to 1 MPa (it includes Table 2's 20 and 300 kPa).
const std::vector<double> kSuctionsPa = {1e3, 2e3, 5e3, 10e3, 20e3, 50e3, 100e3, 300e3, 1e6};
const std::vector<double> kConfiningPa = {10e3, 20e3};
constexpr double kSwccPressurePa = 10e3;
const std::vector<std::string> kItems = {"table2", "phi",   "fig9",  "fig10", "fig12", "fig13",
                                         "fig14",  "fig16", "fig17", "fig18", "fig19"};

struct Options {
  std::string out;
  int particles = 20000;
  std::vector<std::uint64_t> seeds{1};
  std::vector<std::string> only;
  double max_strain = 0.1;
};

// What the asked items need: which submissions.
// Table 2 reads the wet campaign's starting states when that campaign runs anyway; asked alone, it
// gets its eight starts (theta x 20, 300 kPa at sigma3 = 20 kPa) loaded only to kStartStrain.
struct Needs {
  bool dry = false, wet = false, contacts_only = false, swcc = false, table2_starts = false;
};
constexpr double kStartStrain = 0.001;
Needs needs_of(const std::set<std::string>& items) {
  Needs n;
  for (const auto& i : items) {
    if (i == "phi" || i == "fig10" || i == "fig12" || i == "fig19") n.dry = true;
    if (i == "fig10" || i == "fig12" || i == "fig13" || i == "fig14" || i == "fig17" || i == "fig18" || i == "fig19")
      n.wet = true;
    if (i == "fig12") n.contacts_only = true;
    if (i == "fig9" || i == "fig16") n.swcc = true;
  }
  n.table2_starts = items.count("table2") && !n.wet;
  return n;
}

// ---- Submissions, each under a key made from what it asks: a rerun gets the same jobs ----

std::string key_for(const std::string& name, const google::protobuf::Message& m) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    m.SerializeToCodedStream(&coded);
  }
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "reproduce-v1-" + name + "-" + hex;
}

std::unique_ptr<v1::ExperimentService::Stub> stub(const Connection& conn) {
  return v1::ExperimentService::NewStub(conn.channel);
}

v1::ExperimentSpec triaxial_base(const Options& o, const std::string& menisci) {
  v1::ExperimentSpec s;
  s.mutable_scene()->set_particles(o.particles);
  // The dry reference names no mode: a campaign whose only suction is 0 is the dry one.
  if (!menisci.empty()) {
    s.mutable_fluid()->set_menisci(menisci);
    s.mutable_triaxial()->set_wetting("before_loading");
  }
  s.mutable_triaxial()->set_max_axial_strain(o.max_strain);
  return s;
}

std::string submit_campaign(const Connection& conn, const std::string& name, const v1::CampaignSpec& c) {
  v1::SubmitCampaignRequest req;
  *req.mutable_campaign() = c;
  req.set_idempotency_key(key_for(name, c));
  v1::SubmitCampaignResponse resp;
  auto ctx = conn.context();
  check(stub(conn)->SubmitCampaign(ctx.get(), req, &resp), conn);
  return resp.campaign_id();
}

v1::CampaignSpec campaign(const Options& o, const std::string& menisci, const std::vector<double>& thetas,
                          const std::vector<double>& suctions,
                          const std::vector<double>& confining = kConfiningPa) {
  v1::CampaignSpec c;
  *c.mutable_base() = triaxial_base(o, menisci);
  for (double t : thetas) c.add_theta_deg(t);
  for (double s : suctions) c.add_suctions_pa(s);
  for (double s3 : confining) c.add_confining_pa(s3);
  for (auto seed : o.seeds) c.add_seeds(seed);
  return c;
}

struct SwccPath {
  std::string label, id;
  double theta_deg;
  bool wetting;
};

// Section 3.2's two paths at p = 10 kPa: the pseudo-primary wetting path holds menisci at contacts
// only (suction falling from 1 MPa), the pseudo-primary drying path a meniscus at every admissible
// distance (suction rising from 1 kPa). Their gap is Fig. 9's hysteresis; Fig. 16 is the drying one.
std::vector<SwccPath> submit_swcc(const Connection& conn, const Options& o) {
  std::vector<SwccPath> paths;
  for (double theta : kThetasDeg)
    for (bool wetting : {true, false}) {
      v1::ExperimentSpec s;
      s.mutable_scene()->set_particles(o.particles);
      s.mutable_scene()->set_seed(o.seeds.front());
      s.mutable_fluid()->set_menisci(wetting ? "contacts_only" : "all_admissible");
      s.mutable_fluid()->set_theta_deg(theta);
      auto* p = s.mutable_swcc();
      p->set_pressure_pa(kSwccPressurePa);
      std::vector<double> path = kSuctionsPa;  // increasing: drying
      if (wetting) std::reverse(path.begin(), path.end());
      for (double u : path) p->add_suctions_pa(u);
      v1::SubmitExperimentRequest req;
      *req.mutable_spec() = s;
      req.set_idempotency_key(key_for("swcc", s));
      v1::SubmitExperimentResponse resp;
      auto ctx = conn.context();
      check(stub(conn)->SubmitExperiment(ctx.get(), req, &resp), conn);
      char label[64];
      std::snprintf(label, sizeof label, "θ = %g°, %s", theta, wetting ? "wetting (contacts only)" : "drying (all admissible)");
      paths.push_back({label, resp.id(), theta, wetting});
    }
  return paths;
}

// ---- Waiting, with one progress line ----

bool finished(const std::string& state) { return state == "succeeded" || state == "failed" || state == "cancelled"; }

// Waits until every job of the campaigns and every single job has finished; returns the failed
// jobs' ids with their errors.
std::vector<std::string> wait_all(const Connection& conn, const std::vector<std::string>& campaigns,
                                  const std::vector<std::string>& singles, std::ostream& err,
                                  std::chrono::steady_clock::time_point start) {
  // On a terminal one line redrawn in place; into a file or pipe a line every 10 s at most.
  const bool tty = isatty(STDERR_FILENO) != 0;
  double last_line_s = -1e9;
  for (;;) {
    int total = 0, done = 0, running = 0;
    double progress = 0;
    std::vector<std::string> failed;
    auto count = [&](const v1::Job& j) {
      ++total;
      if (finished(j.state())) {
        ++done;
        progress += 1;
        if (j.state() != "succeeded") failed.push_back(j.id() + " (" + j.state() + ": " + j.error() + ")");
      } else {
        progress += j.progress();
        if (j.state() == "running") ++running;
      }
    };
    for (const auto& c : campaigns)
      for (const auto& j : campaign_jobs(conn, c)) count(j);
    for (const auto& id : singles) count(get_job(conn, id));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char line[160];
    std::snprintf(line, sizeof line, "reproduce: %d of %d jobs finished, %d running, %d failed, %.0f %% of the work, %.0f s",
                  done, total, running, static_cast<int>(failed.size()), total ? 100 * progress / total : 100.0, s);
    if (tty) {
      err << "\r" << line << (done == total ? "\n" : "") << std::flush;
    } else if (done == total || s - last_line_s >= 10) {
      err << line << "\n" << std::flush;
      last_line_s = s;
    }
    if (done == total) return failed;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

// ---- The report ----

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

// Initial Sr (%) of the wet campaign's jobs at sigma3 = 20 kPa, by suction and theta (mean over seeds).
std::map<double, std::map<double, double>> table2_of(const v1::CampaignSummary& s) {
  std::map<double, std::map<double, std::vector<double>>> by;
  for (const auto& p : s.points())
    if (p.suction_pa() > 0 && std::abs(p.confining_pa() - 20e3) < 1e-6) by[p.suction_pa()][p.theta_deg()].push_back(p.saturation() * 100);
  std::map<double, std::map<double, double>> out;
  for (const auto& [u, row] : by)
    for (const auto& [t, v] : row) out[u][t] = mean(v);
  return out;
}

// Apparent cohesion (Pa) by theta and suction: the paper's reading, c at the dry friction angle,
// where the summary has it; else the free fit's c; NaN where neither could be estimated.
std::map<double, std::map<double, double>> cohesion_of(const v1::CampaignSummary& s) {
  std::map<double, std::map<double, double>> out;
  for (const auto& r : s.rows()) {
    if (!(r.suction_pa() > 0)) continue;
    out[r.theta_deg()][r.suction_pa()] =
        r.has_cohesion_at_dry_phi_pa() ? r.cohesion_at_dry_phi_pa() : (r.has_cohesion_pa() ? r.cohesion_pa() : std::nan(""));
  }
  return out;
}

std::string fmt(const char* f, double x) {
  if (!std::isfinite(x)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string pa_key(double pa) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", pa);
  return b;
}

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// The header of a table by u_c (rows) and θ (columns, kThetasDeg), with an optional last column.
void theta_table_header(std::ostream& md, const char* last_column = nullptr) {
  md << "| u_c |";
  for (double t : kThetasDeg) md << " θ = " << t << "° |";
  if (last_column) md << " " << last_column << " |";
  md << "\n|---:|";
  for (std::size_t i = 0; i < kThetasDeg.size() + (last_column ? 1 : 0); ++i) md << "---:|";
  md << "\n";
}

// The free fits' φ of the wet rows against the paper's statement that every one equals the dry
// 30.1 ± 0.3° (Section 3.4): a table by θ and u_c, its range and how many are within that band.
// report.json: phi_wet_deg {"θ": {"u_c in Pa": φ or null}}.
void wet_friction_section(const v1::CampaignSummary& s, nlohmann::json& report, std::ostream& md) {
  std::map<double, std::map<double, double>> phi;  // u_c -> θ -> φ
  nlohmann::json j = nlohmann::json::object();
  std::vector<double> fitted;
  for (const auto& r : s.rows()) {
    if (!(r.suction_pa() > 0)) continue;
    const double v = r.has_friction_deg() ? r.friction_deg() : std::nan("");
    phi[r.suction_pa()][r.theta_deg()] = v;
    j[fmt("%g", r.theta_deg())][pa_key(r.suction_pa())] = num(v);
    if (std::isfinite(v)) fitted.push_back(v);
  }
  report["phi_wet_deg"] = j;
  md << "## Friction angle of the wet fits\n\nThe paper: φ is unaffected by the liquid, every fit giving 30.1 ± 0.3°. "
        "Here, the free fit (φ and c) of each θ and u_c over σ3 = 10 and 20 kPa, deg:\n\n";
  theta_table_header(md);
  for (const auto& [u, row] : phi) {
    md << "| " << u / 1e3 << " kPa |";
    for (double t : kThetasDeg) {
      const auto x = row.find(t);
      md << " " << fmt("%.2f", x == row.end() ? std::nan("") : x->second) << " |";
    }
    md << "\n";
  }
  const auto [lo, hi] = std::minmax_element(fitted.begin(), fitted.end());
  const auto within = std::count_if(fitted.begin(), fitted.end(), [](double v) { return std::abs(v - kPaperDryPhiDeg) <= 0.3; });
  md << "\n" << fitted.size() << " fits";
  if (!fitted.empty())
    md << ", φ from " << fmt("%.2f", *lo) << "° to " << fmt("%.2f", *hi) << "°, mean " << fmt("%.2f", mean(fitted)) << "°; "
       << within << " within 30.1 ± 0.3°";
  md << ". The dry free fit for comparison: " << fmt("%.2f", s.has_dry_friction_deg() ? s.dry_friction_deg() : std::nan(""))
     << "° (at Table 1's Y a free fit over 10 and 20 kPa lies about 1° above the c = 0 angle: docs/calibration.md, "
        "\"Why the free fit's c is negative\").\n\n";
}

// ---- Figs. 9 and 16: the suction paths, point by point ----

struct SwccPoint {
  double suction_pa, sr_percent, p_cap_pa, p_chi_pa, p_gamma_pa, overlap;
};
struct SwccCurve {
  const SwccPath* path;
  std::vector<SwccPoint> points;  // in the path's order
};

std::vector<SwccPoint> swcc_points(const std::vector<v1::SeriesRow>& series) {
  std::vector<SwccPoint> out;
  for (const auto& r : series)
    if (r.suction_pa() > 0)
      out.push_back({r.suction_pa(), r.saturation() * 100, r.p_cap_pa(), r.p_chi_pa(), r.p_gamma_pa(),
                     r.overlapping_menisci_fraction()});
  return out;
}

const SwccPoint* point_at(const std::vector<SwccCurve>& curves, double theta, bool wetting, double suction) {
  for (const auto& c : curves)
    if (c.path->theta_deg == theta && c.path->wetting == wetting)
      for (const auto& p : c.points)
        if (std::abs(p.suction_pa - suction) <= 1e-9 * suction) return &p;
  return nullptr;
}

// |value| of a drying curve at a degree of saturation within its range, linear in log S_r between
// its two nearest points; NaN outside the range (no extrapolation).
double at_saturation(const std::vector<SwccPoint>& pts, double sr, double SwccPoint::*field) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double a = pts[i - 1].sr_percent, b = pts[i].sr_percent;
    if (!(a > 0 && b > 0) || sr < std::min(a, b) || sr > std::max(a, b)) continue;
    const double w = a == b ? 0 : (std::log(sr) - std::log(a)) / (std::log(b) - std::log(a));
    return std::abs((1 - w) * (pts[i - 1].*field) + w * (pts[i].*field));
  }
  return std::nan("");
}

// The paper's statements on Fig. 9 (Section 3.2): S_r falls with suction; a larger θ holds less
// water; the pseudo-drying path holds more than the pseudo-wetting one, a "limited hysteresis".
// On Fig. 16 (Section 4.2, the drying paths): at equal S_r, |p_cap| and |p_χ| fall as θ rises while
// |p_γ| rises; S_r changes p_cap little. Each is counted here point by point.
// report.json: swcc {"θ": {"wetting"|"drying": {"u_c in Pa": {sr_percent, p_cap_pa, p_chi_pa,
// p_gamma_pa, overlapping_menisci_fraction}}}}.
void swcc_section(const std::vector<SwccCurve>& curves, nlohmann::json& report, std::ostream& md) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& c : curves)
    for (const auto& p : c.points)
      j[fmt("%g", c.path->theta_deg)][c.path->wetting ? "wetting" : "drying"][pa_key(p.suction_pa)] = {
          {"sr_percent", num(p.sr_percent)}, {"p_cap_pa", num(p.p_cap_pa)}, {"p_chi_pa", num(p.p_chi_pa)},
          {"p_gamma_pa", num(p.p_gamma_pa)}, {"overlapping_menisci_fraction", num(p.overlap)}};
  report["swcc"] = j;

  md << "## Figs. 9 and 16: suction paths at p = " << kSwccPressurePa / 1e3 << " kPa\n\n"
     << "Pseudo-wetting: menisci at contacts only, suction falling from 1 MPa; pseudo-drying: a meniscus at every "
        "admissible distance, suction rising from 1 kPa (Section 3.2). S_r (%), wetting / drying; † where some "
        "particles' wetted caps overlap (the overlap fraction is above 0: the pendular model no longer holds):\n\n";
  theta_table_header(md);
  int hyst_pos = 0, hyst_n = 0, theta_falls = 0, theta_rows = 0;
  double ratio_lo = INFINITY, ratio_hi = -INFINITY;
  for (double u : kSuctionsPa) {
    md << "| " << u / 1e3 << " kPa |";
    std::vector<double> wet_col, dry_col;
    for (double t : kThetasDeg) {
      const auto* w = point_at(curves, t, true, u);
      const auto* d = point_at(curves, t, false, u);
      auto cell = [](const SwccPoint* p) {
        return p ? fmt("%.3g", p->sr_percent) + (p->overlap > 0 ? "†" : "") : std::string("n/a");
      };
      md << " " << cell(w) << " / " << cell(d) << " |";
      wet_col.push_back(w ? w->sr_percent : std::nan(""));
      dry_col.push_back(d ? d->sr_percent : std::nan(""));
      if (w && d) {
        ++hyst_n;
        hyst_pos += d->sr_percent >= w->sr_percent;
        if (w->sr_percent > 0 && w->overlap == 0 && d->overlap == 0) {
          ratio_lo = std::min(ratio_lo, d->sr_percent / w->sr_percent);
          ratio_hi = std::max(ratio_hi, d->sr_percent / w->sr_percent);
        }
      }
    }
    md << "\n";
    for (const auto* col : {&wet_col, &dry_col}) {
      bool falls = std::all_of(col->begin(), col->end(), [](double v) { return std::isfinite(v); });
      for (std::size_t i = 1; falls && i < col->size(); ++i) falls = (*col)[i] < (*col)[i - 1];
      ++theta_rows;
      theta_falls += falls;
    }
  }
  int paths_falling = 0;
  for (const auto& c : curves) {
    std::vector<SwccPoint> by_u = c.points;
    std::sort(by_u.begin(), by_u.end(), [](auto& a, auto& b) { return a.suction_pa < b.suction_pa; });
    bool falls = by_u.size() > 1;
    for (std::size_t i = 1; falls && i < by_u.size(); ++i) falls = by_u[i].sr_percent < by_u[i - 1].sr_percent;
    paths_falling += falls;
  }
  md << "\nS_r falls as u_c rises on " << paths_falling << " of " << curves.size() << " paths. A larger θ holds less "
     << "water at " << theta_falls << " of " << theta_rows << " (path, u_c) rows. Drying holds at least as much as "
     << "wetting at " << hyst_pos << " of " << hyst_n << " (θ, u_c) points";
  if (std::isfinite(ratio_lo))
    md << "; where no caps overlap on either path, drying / wetting is " << fmt("%.3f", ratio_lo) << "–"
       << fmt("%.3f", ratio_hi);
  md << ". The paper: S_r falls with suction, less water for a larger θ (significantly beyond 20°), and a limited "
        "hysteresis between the two paths.\n\n";

  // Fig. 16: the drying paths' Eq. 18 split, kPa.
  std::vector<const SwccCurve*> drying;
  for (double t : kThetasDeg)
    for (const auto& c : curves)
      if (c.path->theta_deg == t && !c.path->wetting) drying.push_back(&c);
  if (drying.empty()) return;
  md << "Fig. 16, the drying paths: p_cap = p_χ + p_γ (Eq. 18), kPa, as p_cap (p_χ, p_γ):\n\n";
  theta_table_header(md);
  for (double u : kSuctionsPa) {
    md << "| " << u / 1e3 << " kPa |";
    for (double t : kThetasDeg) {
      const auto* d = point_at(curves, t, false, u);
      md << " " << (d ? fmt("%.3f", d->p_cap_pa / 1e3) + " (" + fmt("%.3f", d->p_chi_pa / 1e3) + ", " +
                            fmt("%.3f", d->p_gamma_pa / 1e3) + ")"
                      : std::string("n/a"))
         << " |";
    }
    md << "\n";
  }
  // At equal S_r: each point of a drying path against the next smaller θ's path interpolated there.
  int n = 0, cap_falls = 0, chi_falls = 0, gamma_rises = 0;
  for (std::size_t k = 1; k < drying.size(); ++k)
    for (const auto& p : drying[k]->points) {
      const double cap = at_saturation(drying[k - 1]->points, p.sr_percent, &SwccPoint::p_cap_pa);
      if (!std::isfinite(cap)) continue;
      ++n;
      cap_falls += std::abs(p.p_cap_pa) < cap;
      chi_falls += std::abs(p.p_chi_pa) < at_saturation(drying[k - 1]->points, p.sr_percent, &SwccPoint::p_chi_pa);
      gamma_rises += std::abs(p.p_gamma_pa) > at_saturation(drying[k - 1]->points, p.sr_percent, &SwccPoint::p_gamma_pa);
    }
  md << "\nAt equal S_r (each drying point against the next smaller θ's path, interpolated in log S_r within its "
        "range): |p_cap| is lower at the larger θ at "
     << cap_falls << " of " << n << " points, |p_χ| lower at " << chi_falls << ", |p_γ| higher at " << gamma_rises
     << ". The paper: p_cap and p_χ fall in absolute value as θ rises, at every S_r, p_γ rises.\n\n";
  md << "Over each drying path, the range of p_cap against that of p_χ (kPa; the paper: S_r has a minor influence on "
        "p_cap, its two parts changing in opposite directions):\n\n| θ | p_cap | p_χ | p_γ |\n|---:|---:|---:|---:|\n";
  for (const auto* c : drying) {
    auto range = [&](double SwccPoint::*f) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& p : c->points) lo = std::min(lo, p.*f / 1e3), hi = std::max(hi, p.*f / 1e3);
      return fmt("%.3f", lo) + " to " + fmt("%.3f", hi);
    };
    md << "| " << c->path->theta_deg << "° | " << range(&SwccPoint::p_cap_pa) << " | " << range(&SwccPoint::p_chi_pa)
       << " | " << range(&SwccPoint::p_gamma_pa) << " |\n";
  }
  md << "\n";
}

// Fig. 12 point by point: c at θ = 0 with the stretched menisci kept and at contacts only. The
// paper: contacts only gives lower cohesions, which fall monotonically as the water content rises
// (rise with u_c), while the stretched model's c globally rises with the water content.
// report.json: fig12 {"u_c in Pa": {"stretched_pa", "contacts_only_pa"}}.
void fig12_section(const std::map<double, double>& stretched, const std::map<double, double>& contacts_only,
                   nlohmann::json& report, std::ostream& md) {
  nlohmann::json j = nlohmann::json::object();
  md << "## Fig. 12: stretched menisci kept, or menisci at contacts only (θ = 0°)\n\n"
        "Apparent cohesion c (kPa), as in the table of Fig. 10:\n\n"
        "| u_c | cont. + dist. | cont. only | ratio |\n|---:|---:|---:|---:|\n";
  int below = 0, pairs = 0;
  std::vector<double> co;
  for (double u : kSuctionsPa) {
    const double a = stretched.count(u) ? stretched.at(u) : std::nan("");
    const double b = contacts_only.count(u) ? contacts_only.at(u) : std::nan("");
    j[pa_key(u)] = {{"stretched_pa", num(a)}, {"contacts_only_pa", num(b)}};
    if (std::isfinite(a) && std::isfinite(b)) {
      ++pairs;
      below += b < a;
    }
    co.push_back(b);
    md << "| " << u / 1e3 << " kPa | " << fmt("%.2f", a / 1e3) << " | " << fmt("%.2f", b / 1e3) << " | "
       << fmt("%.2f", b / a) << " |\n";
  }
  report["fig12"] = j;
  int rising = 0, steps = 0;
  for (std::size_t i = 1; i < co.size(); ++i)
    if (std::isfinite(co[i]) && std::isfinite(co[i - 1])) {
      ++steps;
      rising += co[i] > co[i - 1];
    }
  md << "\nContacts only below the stretched model at " << below << " of " << pairs
     << " suctions; its c rises with u_c (falls as the water content rises) at " << rising << " of " << steps
     << " steps between neighbouring suctions. The paper: lower cohesions at contacts only, decreasing "
        "monotonically with the water content.\n\n";
}

// Where the study's time went: per submission, its succeeded jobs' wall times (each job's own
// wall_s, as `pendular results` prints it) summed, their share, the shortest and longest job.
// With several workers jobs overlap, so the sum is job-seconds, not the study's wall time.
// report.json: time_by_submission {"name": {jobs, job_seconds, min_s, max_s}}.
struct Submission {
  std::string name, key;  // key: as in report.json's "campaigns"
  std::vector<v1::Job> jobs;  // as listed after the wait (their states are final)
};
void time_section(const Connection& conn, const std::vector<Submission>& subs, nlohmann::json& report,
                  std::ostream& md) {
  struct Sum {
    int jobs = 0;
    double total = 0, lo = INFINITY, hi = 0;
  };
  std::vector<Sum> sums;
  double all = 0;
  for (const auto& s : subs) {
    Sum t;
    for (const auto& job : s.jobs) {
      if (job.state() != "succeeded") continue;
      const double w = job_summary(conn, job.id()).wall_s();
      ++t.jobs;
      t.total += w;
      t.lo = std::min(t.lo, w);
      t.hi = std::max(t.hi, w);
    }
    all += t.total;
    sums.push_back(t);
  }
  nlohmann::json j = nlohmann::json::object();
  md << "## Where the time goes\n\nEach succeeded job's own wall time, summed per submission (job-seconds: with "
        "several workers, jobs run side by side, so the study's wall time is shorter than the sum):\n\n"
        "| submission | jobs | job-seconds | share | shortest job | longest job |\n|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const Sum& t = sums[i];
    if (subs[i].jobs.empty()) continue;
    j[subs[i].key] = {{"jobs", t.jobs}, {"job_seconds", t.total}, {"min_s", num(t.jobs ? t.lo : std::nan(""))},
                       {"max_s", num(t.jobs ? t.hi : std::nan(""))}};
    md << "| " << subs[i].name << " | " << t.jobs << " | " << fmt("%.0f", t.total) << " s | "
       << fmt("%.1f", all > 0 ? 100 * t.total / all : std::nan("")) << " % | "
       << fmt("%.0f", t.jobs ? t.lo : std::nan("")) << " s | " << fmt("%.0f", t.jobs ? t.hi : std::nan("")) << " s |\n";
  }
  report["time_by_submission"] = j;
  md << "\nIn all " << fmt("%.0f", all) << " job-seconds (" << fmt("%.2f", all / 3600) << " h).\n\n";
}

// The figure in both formats; a figure that cannot be drawn is reported, not fatal.
void both_formats(const std::string& dir, const std::string& name, const std::function<void(const std::string&)>& draw,
                  std::vector<std::string>& figures, std::vector<std::string>& problems) {
  for (const char* ext : {".png", ".svg"}) {
    const std::string path = dir + "/" + name + ext;
    try {
      draw(path);
      if (std::string(ext) == ".png") figures.push_back(name);
    } catch (const std::exception& e) {
      problems.push_back(name + ext + ": " + e.what());
      return;
    }
  }
}

// Fig. 12: apparent cohesion at theta = 0 against suction, menisci kept when stretched or not.
void plot_fig12(const std::map<double, double>& stretched, const std::map<double, double>& contacts_only,
                const std::string& out) {
  const std::string head = gnuplot::header(out, 900, 600);
  gnuplot::TempDir tmp;
  const std::string data = tmp.path + "/fig12.dat";
  {
    std::ofstream d(data);
    for (const auto* m : {&stretched, &contacts_only}) {
      for (const auto& [u, c] : *m)
        if (std::isfinite(c)) d << u / 1e3 << " " << c / 1e3 << "\n";
      d << "\n\n";
    }
  }
  std::string s = head;
  s += "set title " + gnuplot::quote("Apparent cohesion at θ = 0°: menisci at contacts and stretched, or at contacts only") + "\n";
  s += "set grid\nset key below\nset logscale x\nset xlabel 'suction u_c (kPa)'\nset ylabel 'apparent cohesion c (kPa)'\n";
  s += "plot " + gnuplot::quote(data) + " index 0 using 1:2 with linespoints lw 2 pt 7 title 'cont. + dist. (stretched menisci kept)', " +
       gnuplot::quote(data) + " index 1 using 1:2 with linespoints lw 2 pt 5 title 'cont. only (menisci lost when contacts open)'\n";
  gnuplot::run(s, tmp.path);
}

int run_reproduce(Context& ctx, const Options& o) {
  std::set<std::string> items(o.only.begin(), o.only.end());
  if (items.empty()) items.insert(kItems.begin(), kItems.end());
  const Needs need = needs_of(items);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw CliError(kUsage, "--out: cannot create " + o.out + ": " + ec.message());
  const auto start = std::chrono::steady_clock::now();
  auto conn = ctx.connection();

  std::string dry, wet, contacts_only;
  std::vector<SwccPath> swcc;
  if (need.dry) dry = submit_campaign(conn, "dry", campaign(o, "", {}, {0}));
  if (need.wet) wet = submit_campaign(conn, "wet", campaign(o, "contacts_then_stretched", kThetasDeg, kSuctionsPa));
  if (need.contacts_only) contacts_only = submit_campaign(conn, "contacts-only", campaign(o, "contacts_only", {0}, kSuctionsPa));
  if (need.swcc) swcc = submit_swcc(conn, o);
  std::string starts;
  if (need.table2_starts) {
    v1::CampaignSpec c = campaign(o, "contacts_then_stretched", kThetasDeg, {20e3, 300e3}, {20e3});
    c.mutable_base()->mutable_triaxial()->set_max_axial_strain(kStartStrain);
    starts = submit_campaign(conn, "table2-starts", c);
  }
  std::vector<std::string> campaigns, singles;
  for (const auto* c : {&dry, &wet, &contacts_only, &starts})
    if (!c->empty()) campaigns.push_back(*c);
  for (const auto& p : swcc) singles.push_back(p.id);
  *ctx.err << "reproduce: campaigns " << (campaigns.empty() ? "none " : "");
  for (const auto& c : campaigns) *ctx.err << c << " ";
  *ctx.err << "and " << singles.size() << " suction paths on " << ctx.server << " (a rerun reuses them)\n";
  const std::vector<std::string> failed = wait_all(conn, campaigns, singles, *ctx.err, start);

  nlohmann::json report;
  report["particles"] = o.particles;
  report["seeds"] = o.seeds;
  report["max_axial_strain"] = o.max_strain;
  report["items"] = std::vector<std::string>(items.begin(), items.end());
  report["campaigns"] = {{"dry", dry}, {"wet", wet}, {"contacts_only", contacts_only}, {"table2_starts", starts}};
  report["failed_jobs"] = failed;
  std::ostringstream md;
  md << "# Reproduction of Duriez & Wan, \"Contact angle mechanical influence in wet granular soils\"\n\n";
  md << "`pendular reproduce --particles " << o.particles << " --max-strain " << o.max_strain << "` on "
     << o.seeds.size() << " seed(s); campaigns: dry " << (dry.empty() ? "-" : dry) << ", wet "
     << (wet.empty() ? "-" : wet) << ", contacts-only " << (contacts_only.empty() ? "-" : contacts_only);
  if (!starts.empty()) md << ", Table 2's starts " << starts << " (loaded to " << kStartStrain << " axial strain)";
  md << ".\n\n";
  if (!failed.empty()) {
    md << "**" << failed.size() << " job(s) failed**; what depends on them is missing or rests on fewer jobs:\n\n";
    for (const auto& f : failed) md << "- " << f << "\n";
    md << "\n";
  }

  v1::CampaignSummary main_summary, co_summary;
  if (!wet.empty()) main_summary = campaign_summary(conn, wet, dry.empty() ? std::vector<std::string>{} : std::vector<std::string>{dry});
  else if (!dry.empty()) main_summary = campaign_summary(conn, dry);
  if (!contacts_only.empty()) co_summary = campaign_summary(conn, contacts_only, dry.empty() ? std::vector<std::string>{} : std::vector<std::string>{dry});

  if (items.count("phi")) {
    const double phi = main_summary.has_dry_friction_deg() ? main_summary.dry_friction_deg() : std::nan("");
    const double c = main_summary.has_dry_cohesion_pa() ? main_summary.dry_cohesion_pa() : std::nan("");
    const double phi0 = main_summary.has_dry_friction_c0_deg() ? main_summary.dry_friction_c0_deg() : std::nan("");
    report["phi_dry_deg"] = num(phi);
    report["cohesion_dry_pa"] = num(c);
    report["phi_dry_c0_deg"] = num(phi0);
    md << "## Dry friction angle\n\nMohr–Coulomb fit of the dry peaks over σ3 = 10 and 20 kPa: φ = "
       << fmt("%.2f", phi) << "° (c = " << fmt("%.0f", c) << " Pa); the paper: " << kPaperDryPhiDeg
       << " ± 0.3°; difference " << fmt("%+.2f", phi - kPaperDryPhiDeg) << "°.\n\n"
       << "The same peaks with c = 0 (σ1 = Kp σ3 through the origin; the `paper` preparation is calibrated on the "
          "free fit above, docs/calibration.md): φ = "
       << fmt("%.2f", phi0) << "°; difference " << fmt("%+.2f", phi0 - kPaperDryPhiDeg) << "°.\n\n";
  }
  if (items.count("table2")) {
    const auto t2 = table2_of(starts.empty() ? main_summary : campaign_summary(conn, starts));
    nlohmann::json j = nlohmann::json::object();
    md << "## Table 2: initial degree of saturation (%) at σ3 = 20 kPa\n\n| u_c | θ | this run | paper | ratio |\n|---:|---:|---:|---:|---:|\n";
    int within = 0, cells = 0;
    for (const auto& cell : kPaperTable2) {
      double ours = std::nan("");
      if (auto r = t2.find(cell.suction_pa); r != t2.end())
        if (auto c = r->second.find(cell.theta_deg); c != r->second.end()) ours = c->second;
      j[pa_key(cell.suction_pa)][fmt("%g", cell.theta_deg)] = num(ours);
      const double ratio = ours / cell.sr_percent;
      ++cells;
      if (std::isfinite(ratio) && std::abs(ratio - 1) <= 0.15) ++within;
      md << "| " << cell.suction_pa / 1e3 << " kPa | " << cell.theta_deg << "° | " << fmt("%.3g", ours) << " | "
         << cell.sr_percent << " | " << fmt("%.2f", ratio) << " |\n";
    }
    report["table2"] = j;
    md << "\n" << within << " of " << cells << " cells within ±15 % of the paper.\n\n";
  }
  if (!wet.empty()) {
    const auto c = cohesion_of(main_summary);
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [t, row] : c)
      for (const auto& [u, v] : row) j[fmt("%g", t)][pa_key(u)] = num(v);
    report["cohesion_pa"] = j;
    md << "## Apparent cohesion c (kPa) by θ and u_c (Fig. 10)\n\nc at the dry friction angle where the dry fit exists"
          " (the paper's reading), else the free fit's c.\n\n";
    theta_table_header(md, "falls with θ");
    int falling = 0, rows = 0;
    for (double u : kSuctionsPa) {
      md << "| " << u / 1e3 << " kPa |";
      std::vector<double> col;
      for (double t : kThetasDeg) {
        double v = std::nan("");
        if (auto r = c.find(t); r != c.end())
          if (auto x = r->second.find(u); x != r->second.end()) v = x->second;
        col.push_back(v);
        md << " " << fmt("%.2f", v / 1e3) << " |";
      }
      bool mono = std::all_of(col.begin(), col.end(), [](double v) { return std::isfinite(v); });
      for (std::size_t i = 1; mono && i < col.size(); ++i) mono = col[i] <= col[i - 1];
      ++rows;
      falling += mono;
      md << " " << (mono ? "yes" : "no") << " |\n";
    }
    report["cohesion_falls_with_theta_rows"] = falling;
    md << "\nThe paper: the apparent cohesion decreases as θ increases, at every suction. Here: " << falling << " of "
       << rows << " suctions.\n\n";
    wet_friction_section(main_summary, report, md);
  }

  {
    std::vector<Submission> subs;
    for (const auto& [name, key, id] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"dry campaign", "dry", dry},
             {"wet campaign", "wet", wet},
             {"contacts-only campaign", "contacts_only", contacts_only},
             {"Table 2's starts", "table2_starts", starts}}) {
      Submission sub{name, key, {}};
      if (!id.empty()) sub.jobs = campaign_jobs(conn, id);
      subs.push_back(std::move(sub));
    }
    Submission paths{"suction paths", "swcc", {}};
    for (const auto& p : swcc) paths.jobs.push_back(get_job(conn, p.id));
    subs.push_back(paths);
    time_section(conn, subs, report, md);
  }

  std::vector<std::string> figures, problems;
  const std::string& dir = o.out;
  if (items.count("fig10")) both_formats(dir, "fig10_strength", [&](const std::string& f) { plot_campaign(main_summary, f); }, figures, problems);
  if (items.count("fig19")) both_formats(dir, "fig19_failure", [&](const std::string& f) { plot_campaign_failure(main_summary, f); }, figures, problems);
  if (items.count("fig12")) {
    const auto a = cohesion_of(main_summary), b = cohesion_of(co_summary);
    const std::map<double, double> empty;
    const auto& sa = a.count(0) ? a.at(0) : empty;
    const auto& sb = b.count(0) ? b.at(0) : empty;
    both_formats(dir, "fig12_stretched_vs_contacts", [&](const std::string& f) { plot_fig12(sa, sb, f); }, figures, problems);
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [u, v] : sb) j[pa_key(u)] = num(v);
    report["cohesion_contacts_only_theta0_pa"] = j;
    fig12_section(sa, sb, report, md);
  }
  // Figs. 13, 14 (q, εv against εa by θ) and 17, 18 (capillary stresses): sigma3 = 20 kPa, the first seed.
  auto jobs_at = [&](double suction) {
    std::vector<const v1::CampaignPoint*> pts;
    for (const auto& p : main_summary.points())
      if (std::abs(p.suction_pa() - suction) < 1e-6 && std::abs(p.confining_pa() - 20e3) < 1e-6 && p.seed() == o.seeds.front())
        pts.push_back(&p);
    std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return a->theta_deg() < b->theta_deg(); });
    return pts;
  };
  for (const auto& [item, suction] : std::vector<std::pair<std::string, double>>{{"fig13", 20e3}, {"fig14", 300e3}}) {
    if (!items.count(item)) continue;
    std::vector<TriaxialCurve> curves;
    for (const auto* p : jobs_at(suction)) curves.push_back({fmt("θ = %g°", p->theta_deg()), job_series(conn, p->job_id())});
    char title[128];
    std::snprintf(title, sizeof title, "u_c = %g kPa, σ3 = 20 kPa, %d particles, seed %llu", suction / 1e3, o.particles,
                  static_cast<unsigned long long>(o.seeds.front()));
    both_formats(dir, item + (suction == 20e3 ? "_theta_20kPa" : "_theta_300kPa"),
                 [&](const std::string& f) {
                   if (curves.empty()) throw CliError(kFailure, "no succeeded job at this suction");
                   plot_triaxial_jobs(title, curves, f);
                 },
                 figures, problems);
  }
  for (const auto& [item, suction] : std::vector<std::pair<std::string, double>>{{"fig17", 20e3}, {"fig18", 300e3}}) {
    if (!items.count(item)) continue;
    std::vector<CampaignJobSeries> jobs;
    for (const auto* p : jobs_at(suction)) jobs.push_back({*p, job_series(conn, p->job_id())});
    both_formats(dir, item + (suction == 20e3 ? "_capillary_20kPa" : "_capillary_300kPa"),
                 [&](const std::string& f) { plot_campaign_capillary(wet, suction, 20e3, jobs, f); }, figures, problems);
  }
  if (items.count("fig9") || items.count("fig16")) {
    std::vector<std::string> labels;
    std::vector<std::vector<v1::SeriesRow>> series;
    std::vector<SwccCurve> curves;
    for (const auto& p : swcc) {
      if (get_job(conn, p.id).state() != "succeeded") continue;
      labels.push_back(p.label);
      series.push_back(job_series(conn, p.id));
      curves.push_back({&p, swcc_points(series.back())});
    }
    swcc_section(curves, report, md);
    both_formats(dir, "fig09_fig16_swcc", [&](const std::string& f) {
      if (series.empty()) throw CliError(kFailure, "no succeeded suction path");
      plot_swcc_jobs(labels, series, f);
    }, figures, problems);
  }
  if (!figures.empty()) {
    md << "## Figures\n\n";
    for (const auto& f : figures) md << "- [" << f << "](" << f << ".png) ([SVG](" << f << ".svg))\n";
    md << "\n";
  }
  if (!problems.empty()) {
    md << "Figures not drawn:\n\n";
    for (const auto& p : problems) md << "- " << p << "\n";
    md << "\n";
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report["figures"] = figures;
  report["figure_problems"] = problems;
  report["wall_s"] = wall;
  md << "Wall time of this invocation: " << fmt("%.0f", wall) << " s (a rerun that finds its jobs finished takes only"
     << " the report's time).\n";
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"report.md", md.str()}, {"report.json", report.dump(2) + "\n"}}) {
    std::ofstream f(o.out + "/" + name);
    f << text;
    if (!f.flush()) throw CliError(kFailure, "cannot write " + o.out + "/" + name);
  }
  *ctx.out << o.out << "/report.md\n";
  return failed.empty() && problems.empty() ? int{kOk} : int{kFailure};
}

}  // namespace

void add_reproduce_command(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand(
      "reproduce",
      "Run the paper's study through the daemon (dry φ, Table 2, SWCC paths, θ × u_c × σ3 triaxials, contacts-only "
      "vs stretched) and write DIR/report.md, DIR/report.json and the figures (PNG and SVG); rerun to resume");
  c->add_option("--out", o->out, "Report directory (created)")->required();
  c->add_option("--particles", o->particles, "Particles per sample (the paper: 20000)")
      ->check(CLI::Range(50, 200000))
      ->capture_default_str();
  c->add_option("--seeds", o->seeds, "Sample seeds, comma-separated (more seeds: means over samples)")
      ->delimiter(',')
      ->capture_default_str();
  c->add_option("--max-strain", o->max_strain, "Axial strain at which each triaxial ends (fraction)")
      ->check(CLI::Range(0.001, 0.5))
      ->capture_default_str();
  c->add_option("--only", o->only, "Only these items, comma-separated: table2, phi, fig9, fig10, fig12, fig13, fig14, fig16, fig17, fig18, fig19")
      ->delimiter(',')
      ->check(CLI::IsMember(kItems));
  c->callback([&ctx, &action, o] { action = [&ctx, o] { return run_reproduce(ctx, *o); }; });
}

}  // namespace pendular::client
