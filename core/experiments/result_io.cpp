#include "experiments/result_io.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

namespace pendular::experiments {

namespace {

using json = nlohmann::ordered_json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Every field, by the name and in the order of pendular.v1.ResultSummary / SeriesRow.
const std::vector<std::pair<const char*, std::function<json(const RunSummary&)>>>& summary_fields() {
  static const std::vector<std::pair<const char*, std::function<json(const RunSummary&)>>> f = {
      {"particles", [](const RunSummary& s) { return json(s.particles); }},
      {"porosity_initial", [](const RunSummary& s) { return num(s.porosity_initial); }},
      {"peak_q_pa", [](const RunSummary& s) { return num(s.peak_q_pa); }},
      {"peak_p_pa", [](const RunSummary& s) { return num(s.peak_p_pa); }},
      {"phi_peak_deg", [](const RunSummary& s) { return num(s.phi_peak_deg); }},
      {"residual_q_pa", [](const RunSummary& s) { return num(s.residual_q_pa); }},
      {"steps", [](const RunSummary& s) { return json(s.steps); }},
      {"wall_s", [](const RunSummary& s) { return num(s.wall_s); }},
      {"particle_steps_per_s", [](const RunSummary& s) { return num(s.particle_steps_per_s); }},
      {"contacts_per_particle", [](const RunSummary& s) { return num(s.contacts_per_particle); }},
      {"porosity", [](const RunSummary& s) { return num(s.porosity); }},
      {"p_pa", [](const RunSummary& s) { return num(s.p_pa); }},
      {"coordination", [](const RunSummary& s) { return num(s.coordination); }},
      {"saturation", [](const RunSummary& s) { return num(s.saturation); }},
      {"eta_cont_peak", [](const RunSummary& s) { return num(s.eta_cont_peak); }},
      {"p_cont_at_peak_pa", [](const RunSummary& s) { return num(s.p_cont_at_peak_pa); }},
      {"q_cont_at_peak_pa", [](const RunSummary& s) { return num(s.q_cont_at_peak_pa); }},
      {"strain_at_peak", [](const RunSummary& s) { return num(s.strain_at_peak); }},
      {"residual_p_pa", [](const RunSummary& s) { return num(s.residual_p_pa); }},
      {"phi_residual_deg", [](const RunSummary& s) { return num(s.phi_residual_deg); }},
      {"max_lateral_error", [](const RunSummary& s) { return num(s.max_lateral_error); }},
      {"axial_strain_rate_per_s", [](const RunSummary& s) { return num(s.axial_strain_rate_per_s); }},
      {"inertial_number", [](const RunSummary& s) { return num(s.inertial_number); }},
      {"timestep_s", [](const RunSummary& s) { return num(s.timestep_s); }},
      {"critical_timestep_s", [](const RunSummary& s) { return num(s.critical_timestep_s); }},
      {"preparation_steps", [](const RunSummary& s) { return json(s.preparation_steps); }},
      {"loading_steps", [](const RunSummary& s) { return json(s.loading_steps); }},
      {"unbalanced", [](const RunSummary& s) { return num(s.unbalanced); }},
      {"converged", [](const RunSummary& s) { return json(s.converged); }},
      {"completed", [](const RunSummary& s) { return json(s.completed); }},
      {"pairs_without_bridge", [](const RunSummary& s) { return json(s.pairs_without_bridge); }},
  };
  return f;
}

using RowField = std::pair<const char*, std::function<json(const SeriesRecord&)>>;
const std::vector<RowField>& row_fields() {
  static const std::vector<RowField> f = {
      {"step", [](const SeriesRecord& r) { return json(r.step); }},
      {"axial_strain", [](const SeriesRecord& r) { return num(r.axial_strain); }},
      {"volumetric_strain", [](const SeriesRecord& r) { return num(r.volumetric_strain); }},
      {"p_pa", [](const SeriesRecord& r) { return num(r.p_pa); }},
      {"q_pa", [](const SeriesRecord& r) { return num(r.q_pa); }},
      {"porosity", [](const SeriesRecord& r) { return num(r.porosity); }},
      {"coordination", [](const SeriesRecord& r) { return num(r.coordination); }},
      {"sigma_axial_pa", [](const SeriesRecord& r) { return num(r.sigma_axial_pa); }},
      {"sigma_lateral_pa", [](const SeriesRecord& r) { return num(r.sigma_lateral_pa); }},
      {"p_cont_pa", [](const SeriesRecord& r) { return num(r.p_cont_pa); }},
      {"q_cont_pa", [](const SeriesRecord& r) { return num(r.q_cont_pa); }},
      {"saturation", [](const SeriesRecord& r) { return num(r.saturation); }},
      {"menisci", [](const SeriesRecord& r) { return json(r.menisci); }},
      {"p_cap_pa", [](const SeriesRecord& r) { return num(r.p_cap_pa); }},
      {"q_cap_pa", [](const SeriesRecord& r) { return num(r.q_cap_pa); }},
      {"p_chi_pa", [](const SeriesRecord& r) { return num(r.p_chi_pa); }},
      {"p_gamma_pa", [](const SeriesRecord& r) { return num(r.p_gamma_pa); }},
      {"p_cap_forces_pa", [](const SeriesRecord& r) { return num(r.p_cap_forces_pa); }},
      {"suction_pa", [](const SeriesRecord& r) { return num(r.suction_pa); }},
      {"overlapping_menisci_fraction", [](const SeriesRecord& r) { return num(r.overlapping_menisci_fraction); }},
      {"time_s", [](const SeriesRecord& r) { return num(r.time_s); }},
      {"unbalanced", [](const SeriesRecord& r) { return num(r.unbalanced); }},
      {"pairs_without_bridge", [](const SeriesRecord& r) { return json(r.pairs_without_bridge); }},
  };
  return f;
}

const std::vector<std::string> kSwccColumns = {
    "suction_pa", "saturation", "menisci",  "porosity",          "coordination",
    "p_pa",       "q_pa",       "p_cap_pa", "q_cap_pa",          "p_chi_pa",
    "p_gamma_pa", "p_cap_forces_pa",        "overlapping_menisci_fraction", "unbalanced", "pairs_without_bridge", "step"};

std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v.get<double>());
    return ec == std::errc() ? std::string(buf, end) : std::string();
  }
  return v.dump();
}

json row_json(const SeriesRecord& r) {
  json o = json::object();
  for (const auto& [name, get] : row_fields()) o[name] = get(r);
  return o;
}

}  // namespace

std::vector<std::string> series_columns(const std::string& kind) {
  if (kind == "swcc") return kSwccColumns;
  std::vector<std::string> out;
  for (const auto& f : row_fields()) out.emplace_back(f.first);
  return out;
}

std::string series_csv(const RunResult& r) {
  const auto cols = series_columns(r.kind);
  std::string out;
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cols[i];
  out += "\n";
  for (const auto& rec : r.series) {
    const json o = row_json(rec);
    for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cell(o.at(cols[i]));
    out += "\n";
  }
  return out;
}

std::string result_json(const RunResult& r, bool with_series, const ResultExtras& extras) {
  json doc = json::object();
  doc["kind"] = r.kind;
  json s = json::object();
  for (const auto& [name, get] : summary_fields()) s[name] = get(r.summary);
  doc["summary"] = std::move(s);
  if (with_series) {
    json series = json::array();
    for (const auto& rec : r.series) series.push_back(row_json(rec));
    doc["series"] = std::move(series);
  }
  if (extras.vtk) {
    doc["vtk_dir"] = extras.vtk_dir;
    doc["vtk_records"] = extras.vtk_records;
  }
  return doc.dump();
}

std::vector<std::string> write_result_dir(const std::string& dir, const RunResult& r) {
  std::filesystem::create_directories(dir);
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + path);
  };
  std::vector<std::string> written;
  const std::string json_path = (std::filesystem::path(dir) / "result.json").string();
  write(json_path, result_json(r) + "\n");
  written.push_back(json_path);
  if (!r.series.empty()) {
    const std::string csv_path = (std::filesystem::path(dir) / (r.kind + ".csv")).string();
    write(csv_path, series_csv(r));
    written.push_back(csv_path);
  }
  return written;
}

}  // namespace pendular::experiments
