#include "plot.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

#include "gnuplot.h"
#include "rpc.h"

namespace pendular::client {

using gnuplot::quote;
using gnuplot::TempDir;

namespace {

// A suction path (rows carry suction_pa): Fig. 9, S_r against u_c, and Fig. 16, p_cap, p_chi and
// p_gamma against S_r.
void plot_swcc(const std::string& job_id, const std::vector<pendular::v1::SeriesRow>& series,
               const std::string& head) {
  TempDir tmp;
  const std::string data = tmp.path + "/swcc.dat";
  bool sr_positive = true;
  {
    std::ofstream d(data);
    d << "# suction_kpa saturation_percent p_cap_kpa p_chi_kpa p_gamma_kpa\n";
    for (const auto& r : series) {
      if (!(r.suction_pa() > 0)) continue;
      sr_positive = sr_positive && r.saturation() > 0;
      d << r.suction_pa() / 1e3 << " " << r.saturation() * 100 << " " << r.p_cap_pa() / 1e3 << " "
        << r.p_chi_pa() / 1e3 << " " << r.p_gamma_pa() / 1e3 << "\n";
    }
  }
  std::string s = head;
  s += "set multiplot layout 1,2 title " + quote("Suction path at constant p, job " + job_id) + "\n";
  s += "set grid\n";
  s += "set key off\nset logscale x\nset xlabel 'suction u_c (kPa)'\nset ylabel 'degree of saturation S_r (%)'\n";
  s += "plot " + quote(data) + " using 1:2 with linespoints lw 2 pt 7\n";
  s += "unset logscale x\n";
  if (sr_positive) s += "set logscale x\n";  // S_r spans decades; a zero cannot go on a log axis
  s += "set key top right\nset xlabel 'degree of saturation S_r (%)'\nset ylabel 'capillary stress (kPa)'\n";
  s += "plot " + quote(data) + " using 2:3 with linespoints lw 2 pt 7 title 'p_{cap}', " + quote(data) +
       " using 2:4 with linespoints lw 2 pt 5 title 'p_{/Symbol c}', " + quote(data) +
       " using 2:5 with linespoints lw 2 pt 9 title 'p_{/Symbol g}'\n";
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

}  // namespace

void plot_job(const std::string& kind, const std::string& job_id, const std::vector<pendular::v1::SeriesRow>& series,
              const std::string& out, const std::string& title) {
  const std::string head = gnuplot::header(out);  // checks the extension first
  if (series.empty()) throw CliError(kFailure, "job " + job_id + " recorded no time series to plot");
  if (kind == "swcc") return plot_swcc(job_id, series, head);
  plot_triaxial_jobs(title.empty() ? "job " + job_id : title, {{job_id, series}}, out);
}

void plot_triaxial_jobs(const std::string& title, const std::vector<TriaxialCurve>& curves, const std::string& out) {
  const std::string head = gnuplot::header(out, 1400, 600);
  TempDir tmp;
  const std::string data = tmp.path + "/series.dat";
  {
    std::ofstream d(data);
    for (const auto& c : curves) {
      if (c.series.empty()) throw CliError(kFailure, c.label + " recorded no time series to plot");
      d << "# " << c.label << ": axial_strain_percent volumetric_strain_percent q_kpa p_kpa\n";
      for (const auto& r : c.series)
        d << r.axial_strain() * 100 << " " << r.volumetric_strain() * 100 << " " << r.q_pa() / 1e3 << " "
          << r.p_pa() / 1e3 << "\n";
      d << "\n\n";
    }
  }
  const bool legend = curves.size() > 1;
  std::string s = head;
  s += "set multiplot layout 1,2 title " + quote("Triaxial compression: " + title) + "\n";
  // The legend goes below the panels, never over the curves.
  s += "set grid\n" + std::string(legend ? "set key below\n" : "set key off\n");
  auto panel = [&](const std::string& cols) {
    std::string p = "plot ";
    for (std::size_t i = 0; i < curves.size(); ++i) {
      if (i) p += ", ";
      p += quote(data) + " index " + std::to_string(i) + " using " + cols + " with lines lw 2 lc " +
           std::to_string(i + 1) + " title " + quote(curves[i].label);
    }
    return p + "\n";
  };
  s += "set xlabel 'axial strain {/Symbol e}_a (%)'\nset ylabel 'deviator q (kPa)'\n" + panel("1:3");
  s += "set ylabel 'volumetric strain {/Symbol e}_v (%, contraction > 0)'\n" + panel("1:2");
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

void plot_campaign(const pendular::v1::CampaignSummary& summary, const std::string& out) {
  const std::string head = gnuplot::header(out);
  TempDir tmp;
  // One data block per suction, rows by theta.
  std::map<double, std::vector<const pendular::v1::StrengthRow*>> by_suction;
  for (const auto& r : summary.rows()) by_suction[r.suction_pa()].push_back(&r);
  if (by_suction.empty()) throw CliError(kFailure, "campaign " + summary.campaign_id() + " has no rows to plot");
  const std::string data = tmp.path + "/strength.dat";
  {
    std::ofstream d(data);
    for (const auto& [suction, rows] : by_suction) {
      d << "# suction " << suction << " Pa\n";
      // What was not estimated is NaN (gnuplot skips the point), never a 0 on the figure.
      auto val = [](bool has, double v) { return has ? std::to_string(v) : std::string("NaN"); };
      for (const auto* r : rows)
        d << r->theta_deg() << " " << val(r->has_cohesion_pa(), r->cohesion_pa() / 1e3) << " "
          << val(r->has_friction_deg(), r->friction_deg()) << " "
          << val(r->has_cohesion_at_dry_phi_pa(), r->cohesion_at_dry_phi_pa() / 1e3) << " "
          << val(r->has_cohesion_at_dry_phi_stderr_pa(), r->cohesion_at_dry_phi_stderr_pa() / 1e3) << "\n";
      d << "\n\n";
    }
  }
  // The third panel needs the dry reference and something wet to set against it.
  const bool at_dry_phi = summary.has_dry_friction_deg() &&
                          std::any_of(summary.rows().begin(), summary.rows().end(),
                                      [](const auto& r) { return r.suction_pa() > 0 && r.has_cohesion_at_dry_phi_pa(); });
  std::string s = head;
  s += "set multiplot layout 1," + std::string(at_dry_phi ? "3" : "2") + " title " +
       quote("Campaign " + summary.campaign_id() + ": Mohr–Coulomb fit of peaks (total stresses)") + "\n";
  s += "set grid\nset key below\nset xlabel 'contact angle {/Symbol q} (deg)'\n";
  auto plot_column = [&](const std::string& using_cols, const std::string& style, bool wet_only) {
    std::string p = "plot ";
    int i = 0;
    bool first = true;
    for (const auto& [suction, rows] : by_suction) {
      const int index = i++;
      if (wet_only && suction == 0) continue;
      if (!first) p += ", ";
      first = false;
      char label[64];
      std::snprintf(label, sizeof label, suction == 0 ? "dry" : "u_c = %g kPa", suction / 1e3);
      // One colour and one point shape per suction, the same in every panel: gnuplot cycles 8
      // colours, and a campaign has up to 10 series (the dry one and the paper's 9 suctions).
      static constexpr int kShapes[] = {7, 5, 9, 11, 13, 6, 4, 8, 10, 12};
      p += quote(data) + " index " + std::to_string(index) + " using " + using_cols + " with " + style + " pt " +
           std::to_string(kShapes[index % std::size(kShapes)]) + " lc " + std::to_string(index + 1) + " title " +
           quote(label);
    }
    return p + "\n";
  };
  s += "set ylabel 'apparent cohesion c (kPa), free fit'\n" + plot_column("1:2", "linespoints lw 2", false);
  s += "set ylabel 'friction angle {/Symbol f} (deg), free fit'\n" + plot_column("1:3", "linespoints lw 2", false);
  if (at_dry_phi) {
    char yl[128];
    std::snprintf(yl, sizeof yl, "c at the dry {/Symbol f} = %.2f deg (kPa, +- standard error)", summary.dry_friction_deg());
    s += "set ylabel " + quote(yl) + "\n" + plot_column("1:4:5", "yerrorlines lw 2", true);
  }
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

}  // namespace pendular::client
