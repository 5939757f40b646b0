#include "plot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "rpc.h"

namespace pendular::client {

namespace {

// The gnuplot terminal for the output's extension.
std::string terminal_for(const std::string& out) {
  const auto ext = std::filesystem::path(out).extension().string();
  if (ext == ".png") return "pngcairo size 1200,500 enhanced font 'sans,10'";
  if (ext == ".svg") return "svg size 1200,500 enhanced font 'sans,10'";
  throw CliError(kUsage, "--out must end in .png or .svg, got '" + out + "'");
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

void run_gnuplot(const std::string& script_text, const std::string& dir) {
  const std::string script = dir + "/plot.gp";
  std::ofstream(script) << script_text;
  const std::string log = dir + "/gnuplot.log";
  pid_t pid = ::fork();
  if (pid == 0) {
    int devnull = ::open("/dev/null", O_WRONLY);
    int logfd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(devnull, 1);
    ::dup2(logfd, 2);  // gnuplot's warnings (e.g. a flat range) are not the user's business
    execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) == 127)
    throw CliError(kFailure, "gnuplot is not installed (deploy/install-deps.sh installs gnuplot-nox)");
  if (WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::string first;
    std::getline(in, first);
    throw CliError(kFailure, "gnuplot failed: " + first);
  }
}

struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/pendular-plot-XXXXXX";
    if (!::mkdtemp(tmpl)) throw CliError(kFailure, "cannot create a temporary directory");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

void plot_job(const std::string& job_id, const std::vector<pendular::v1::SeriesRow>& series, const std::string& out) {
  const std::string term = terminal_for(out);
  if (series.empty()) throw CliError(kFailure, "job " + job_id + " recorded no time series to plot");
  TempDir tmp;
  const std::string data = tmp.path + "/series.dat";
  {
    std::ofstream d(data);
    d << "# axial_strain volumetric_strain q_kpa p_kpa\n";
    for (const auto& r : series)
      d << r.axial_strain() * 100 << " " << r.volumetric_strain() * 100 << " " << r.q_pa() / 1e3 << " "
        << r.p_pa() / 1e3 << "\n";
  }
  std::string s;
  s += "set terminal " + term + "\nset output " + quote(std::filesystem::absolute(out).string()) + "\n";
  s += "set multiplot layout 1,2 title " + quote("Triaxial compression, job " + job_id) + "\n";
  s += "set grid\nset key off\n";
  s += "set xlabel 'axial strain {/Symbol e}_a (%)'\nset ylabel 'deviator q (kPa)'\n";
  s += "plot " + quote(data) + " using 1:3 with lines lw 2\n";
  s += "set ylabel 'volumetric strain {/Symbol e}_v (%, contraction > 0)'\n";
  s += "plot " + quote(data) + " using 1:2 with lines lw 2\n";
  s += "unset multiplot\n";
  run_gnuplot(s, tmp.path);
}

void plot_campaign(const pendular::v1::CampaignSummary& summary, const std::string& out) {
  const std::string term = terminal_for(out);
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
      for (const auto* r : rows) d << r->theta_deg() << " " << r->cohesion_pa() / 1e3 << " " << r->friction_deg() << "\n";
      d << "\n\n";
    }
  }
  std::string titles;
  std::string s;
  s += "set terminal " + term + "\nset output " + quote(std::filesystem::absolute(out).string()) + "\n";
  s += "set multiplot layout 1,2 title " + quote("Campaign " + summary.campaign_id() + ": Mohr–Coulomb fit of peaks") + "\n";
  s += "set grid\nset key outside bottom\nset xlabel 'contact angle {/Symbol q} (deg)'\n";
  auto plot_column = [&](int col) {
    std::string p = "plot ";
    int i = 0;
    for (const auto& [suction, rows] : by_suction) {
      if (i) p += ", ";
      char label[64];
      std::snprintf(label, sizeof label, "u_c = %g kPa", suction / 1e3);
      p += quote(data) + " index " + std::to_string(i) + " using 1:" + std::to_string(col) +
           " with linespoints lw 2 pt 7 title " + quote(label);
      ++i;
    }
    return p + "\n";
  };
  s += "set ylabel 'apparent cohesion c (kPa)'\n" + plot_column(2);
  s += "set ylabel 'friction angle {/Symbol f} (deg)'\n" + plot_column(3);
  s += "unset multiplot\n";
  run_gnuplot(s, tmp.path);
}

}  // namespace pendular::client
