#include "plot_wet.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "gnuplot.h"
#include "rpc.h"

namespace pendular::client {

namespace {

std::string kpa_label(double pa) {
  char b[48];
  std::snprintf(b, sizeof b, "%g kPa", pa / 1e3);
  return b;
}

}  // namespace

void plot_campaign_capillary(const std::string& campaign_id, double suction_pa, double confining_pa,
                             const std::vector<CampaignJobSeries>& jobs, const std::string& out) {
  const std::string head = gnuplot::header(out, 1500, 480);
  std::vector<const CampaignJobSeries*> wet;
  for (const auto& j : jobs)
    if (j.point.suction_pa() > 0 && !j.series.empty()) wet.push_back(&j);
  if (wet.empty())
    throw CliError(kFailure, "campaign " + campaign_id + " has no finished wet job at u_c = " + kpa_label(suction_pa) +
                                 " and sigma3 = " + kpa_label(confining_pa) + " to plot");
  gnuplot::TempDir tmp;
  const std::string data = tmp.path + "/capillary.dat";
  std::string titles;
  {
    std::ofstream d(data);
    for (const auto* j : wet) {
      d << "# job " << j->point.job_id() << " theta " << j->point.theta_deg() << " deg\n";
      d << "# axial_strain_percent p_cap_kpa q_cap_kpa eta_cap\n";
      for (const auto& r : j->series) {
        const double eta = r.p_cap_pa() != 0 ? std::abs(r.q_cap_pa() / r.p_cap_pa()) : 0.0;
        d << r.axial_strain() * 100 << " " << r.p_cap_pa() / 1e3 << " " << r.q_cap_pa() / 1e3 << " " << eta << "\n";
      }
      d << "\n\n";
    }
  }
  auto panel = [&](int col) {
    std::string p = "plot ";
    for (std::size_t i = 0; i < wet.size(); ++i) {
      char label[96];
      std::snprintf(label, sizeof label, "{/Symbol q} = %g deg, seed %llu", wet[i]->point.theta_deg(),
                    static_cast<unsigned long long>(wet[i]->point.seed()));
      if (i) p += ", ";
      p += gnuplot::quote(data) + " index " + std::to_string(i) + " using 1:" + std::to_string(col) +
           " with lines lw 2 title " + gnuplot::quote(label);
    }
    return p + "\n";
  };
  std::string s = head;
  s += "set multiplot layout 1,3 title " +
       gnuplot::quote("Campaign " + campaign_id + ": capillary stresses (Eq. 17) during triaxial loading, u_c = " +
                      kpa_label(suction_pa) + ", {/Symbol s}_3 = " + kpa_label(confining_pa)) +
       "\n";
  s += "set grid\nset key bottom right\nset xlabel 'axial strain {/Symbol e}_a (%)'\n";
  s += "set ylabel 'p_{cap} (kPa, compression > 0)'\n" + panel(2);
  s += "set ylabel 'q_{cap} (kPa)'\n" + panel(3);
  s += "set ylabel '{/Symbol h}_{cap} = |q_{cap} / p_{cap}|'\n" + panel(4);
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

void plot_swcc_jobs(const std::vector<std::string>& labels, const std::vector<std::vector<pendular::v1::SeriesRow>>& series,
                    const std::string& out) {
  const std::string head = gnuplot::header(out, 1800, 600);
  gnuplot::TempDir tmp;
  const std::string data = tmp.path + "/swcc.dat";
  {
    std::ofstream d(data);
    for (std::size_t i = 0; i < series.size(); ++i) {
      d << "# " << labels[i] << "\n# suction_kpa saturation_percent p_cap_kpa p_chi_kpa p_gamma_kpa\n";
      for (const auto& r : series[i])
        if (r.suction_pa() > 0 && r.saturation() > 0)  // log axes: S_r = 0 (no menisci) is not drawn
          d << r.suction_pa() / 1e3 << " " << r.saturation() * 100 << " " << r.p_cap_pa() / 1e3 << " "
            << r.p_chi_pa() / 1e3 << " " << r.p_gamma_pa() / 1e3 << "\n";
      d << "\n\n";
    }
  }
  auto panel = [&](int xcol, int ycol) {
    std::string p = "plot ";
    for (std::size_t i = 0; i < series.size(); ++i) {
      if (i) p += ", ";
      p += gnuplot::quote(data) + " index " + std::to_string(i) + " using " + std::to_string(xcol) + ":" +
           std::to_string(ycol) + " with linespoints lw 2 pt " + std::to_string(5 + 2 * (i % 6)) + " title " +
           gnuplot::quote(labels[i]) + " noenhanced";  // mode names hold underscores
    }
    return p + "\n";
  };
  std::string s = head;
  s += "set multiplot layout 1,4 title 'Suction paths at constant p: S_r against u_c (Fig. 9) and capillary stresses "
       "(Eq. 18, Fig. 16)'\n";
  // One legend for the four panels, below them all, outside the data: every panel keeps the same
  // bottom margin, and only the first draws its key, at screen coordinates under the row.
  s += "set grid\nset tmargin at screen 0.90\nset bmargin at screen 0.34\n";
  s += "set key at screen 0.5, 0.16 center center horizontal maxcols 4 maxrows 2 font ',10'\n";
  s += "set logscale x\nset xlabel 'suction u_c (kPa)'\nset ylabel 'degree of saturation S_r (%)'\nset logscale y\n" +
       panel(1, 2);
  s += "unset key\nunset logscale y\nset xlabel 'degree of saturation S_r (%)'\n";
  s += "set ylabel 'p_{cap} (kPa)'\n" + panel(2, 3);
  s += "set ylabel 'p_{/Symbol c} (kPa)'\n" + panel(2, 4);
  s += "set ylabel 'p_{/Symbol g} (kPa)'\n" + panel(2, 5);
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

void plot_campaign_failure(const pendular::v1::CampaignSummary& summary, const std::string& out) {
  const std::string head = gnuplot::header(out, 1200, 520);
  // One block per theta (dry jobs, suction 0, apart under theta = -1).
  std::map<double, std::vector<const pendular::v1::CampaignPoint*>> groups;
  for (const auto& p : summary.points()) groups[p.suction_pa() > 0 ? p.theta_deg() : -1.0].push_back(&p);
  if (groups.empty())
    throw CliError(kFailure, "campaign " + summary.campaign_id() + " has no finished job to plot");
  gnuplot::TempDir tmp;
  const std::string data = tmp.path + "/failure.dat";
  {
    std::ofstream d(data);
    for (const auto& [theta, pts] : groups) {
      d << "# theta " << theta << " deg (-1: dry)\n# p_kpa q_kpa p_cont_kpa q_cont_kpa saturation_percent\n";
      for (const auto* p : pts)
        d << p->peak_p_pa() / 1e3 << " " << p->peak_q_pa() / 1e3 << " " << p->p_cont_at_peak_pa() / 1e3 << " "
          << p->q_cont_at_peak_pa() / 1e3 << " " << p->saturation() * 100 << "\n";
      d << "\n\n";
    }
  }
  // The dry failure line q = M p (M the mean q/p of the dry jobs) in both panels: in contact
  // stresses the wet points fall on it (the paper's Fig. 19), in total stresses they lie above it.
  double m_dry = 0;
  int n_dry = 0;
  if (const auto it = groups.find(-1.0); it != groups.end())
    for (const auto* p : it->second)
      if (p->peak_p_pa() > 0) {
        m_dry += p->peak_q_pa() / p->peak_p_pa();
        ++n_dry;
      }
  if (n_dry > 0) m_dry /= n_dry;
  auto panel = [&](int xcol, int ycol) {
    std::string p = "plot ";
    if (n_dry > 0) {
      char line[96];
      std::snprintf(line, sizeof line, "%.6g * x with lines dt 2 lc rgb 'gray40' title 'dry q/p = %.3f', ", m_dry, m_dry);
      p += line;
    }
    int i = 0;
    for (const auto& [theta, pts] : groups) {
      char label[64];
      if (theta < 0)
        std::snprintf(label, sizeof label, "dry");
      else
        std::snprintf(label, sizeof label, "{/Symbol q} = %g deg", theta);
      if (i) p += ", ";
      p += gnuplot::quote(data) + " index " + std::to_string(i) + " using " + std::to_string(xcol) + ":" +
           std::to_string(ycol) + " with points pt " + std::to_string(5 + 2 * (i % 6)) + " ps 1.5 title " +
           gnuplot::quote(label);
      ++i;
    }
    return p + "\n";
  };
  std::string s = head;
  s += "set multiplot layout 1,2 title " +
       gnuplot::quote("Campaign " + summary.campaign_id() + ": failure points in total and in contact stresses") + "\n";
  s += "set grid\nset key top left\nset xrange [0:*]\nset yrange [0:*]\n";
  s += "set xlabel 'p at the peak of q (kPa, total stress)'\nset ylabel 'q at the peak (kPa, total stress)'\n" +
       panel(1, 2);
  s += "set xlabel 'p_{cont} (kPa, contact stress, Eq. 15)'\nset ylabel 'q_{cont} at the largest q_{cont}/p_{cont} (kPa)'\n" +
       panel(3, 4);
  s += "unset multiplot\n";
  gnuplot::run(s, tmp.path);
}

}  // namespace pendular::client
