#include "job_labels.h"

#include <cstdio>

namespace pendular::client {

namespace {
std::string kpa(double pa) {
  char b[64];
  std::snprintf(b, sizeof b, "%g kPa", pa / 1e3);
  return b;
}
}  // namespace

std::vector<std::pair<std::string, std::string>> job_facets(const pendular::v1::Job& job) {
  const auto& spec = job.spec();
  const auto& fluid = spec.fluid();
  const bool dry = fluid.menisci() == "dry" || !(fluid.suction_pa() > 0);
  char theta[32];
  std::snprintf(theta, sizeof theta, "%g°", fluid.theta_deg());
  std::vector<std::pair<std::string, std::string>> f;
  f.emplace_back("θ", dry ? "dry" : theta);
  f.emplace_back("u_c", dry ? "dry" : kpa(fluid.suction_pa()));
  if (spec.has_triaxial()) f.emplace_back("σ3", kpa(spec.triaxial().confining_pa()));
  if (spec.has_isotropic()) f.emplace_back("p", kpa(spec.isotropic().pressure_pa()));
  f.emplace_back("particles", std::to_string(spec.scene().particles()));
  if (!dry) f.emplace_back("menisci", fluid.menisci());
  f.emplace_back("seed", std::to_string(spec.scene().seed()));
  return f;
}

FigureLabels figure_labels(const std::vector<pendular::v1::Job>& jobs) {
  FigureLabels out;
  if (jobs.empty()) return out;
  std::vector<std::vector<std::pair<std::string, std::string>>> all;
  for (const auto& j : jobs) all.push_back(job_facets(j));
  std::vector<std::pair<std::string, std::string>> common;
  std::vector<bool> varies(all.front().size(), false);
  for (std::size_t k = 0; k < all.front().size(); ++k) {
    for (const auto& f : all)
      if (f.size() != all.front().size() || f[k] != all.front()[k]) varies[k] = true;
    if (!varies[k]) common.push_back(all.front()[k]);
  }
  // "θ = dry, u_c = dry" reads as one word.
  auto tidy = [](std::vector<std::pair<std::string, std::string>> f) {
    if (f.size() >= 2 && f[0].second == "dry" && f[1].second == "dry") {
      f.erase(f.begin() + 1);
      f[0] = {"", "dry"};
    }
    std::string s;
    for (const auto& [name, value] : f) {
      if (!s.empty()) s += ", ";
      s += name.empty() ? value : name == "particles" ? value + " particles" : name + " = " + value;
    }
    return s;
  };
  out.common = tidy(common);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::vector<std::pair<std::string, std::string>> differing;
    for (std::size_t k = 0; k < all[i].size() && k < varies.size(); ++k)
      if (varies[k]) differing.push_back(all[i][k]);
    out.curves.push_back(differing.empty() ? jobs[i].id() : tidy(differing));
  }
  return out;
}

}  // namespace pendular::client
