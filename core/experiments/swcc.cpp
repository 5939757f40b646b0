#include "experiments/swcc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem/measurements.h"

namespace pendular::experiments {

namespace {

constexpr std::size_t kMaxDistinctSuctions = 64;  // a scene table holds at most 64 suctions
constexpr std::size_t kMaxPathPoints = 1000;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Maps a phase's progress onto the whole path: the preparation is the first of n + 1 points.
class PathObserver final : public Observer {
 public:
  PathObserver(Observer& inner, std::size_t points) : inner_(inner), points_(static_cast<double>(points + 1)) {}
  void begin_point(std::size_t index, std::size_t count) {
    index_ = index + 1;
    phase_ = "suction " + std::to_string(index + 1) + "/" + std::to_string(count);
  }
  void on_progress(const Progress& p) override {
    Progress out = p;
    if (index_ == 0) {
      out.fraction = std::clamp(p.fraction, 0.0, 1.0) / points_;
    } else {
      out.phase = phase_;
      out.fraction = static_cast<double>(index_) / points_;
    }
    out.fraction = std::max(out.fraction, last_);  // never runs backwards (a servo's p oscillates)
    last_ = out.fraction;
    out.eta_s = -1.0;
    inner_.on_progress(out);
  }
  bool cancel_requested() override { return inner_.cancel_requested(); }

 private:
  Observer& inner_;
  double points_;
  std::size_t index_ = 0;
  std::string phase_;
  double last_ = 0.0;
};

}  // namespace

void validate(const SwccSpec& spec) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(!spec.suctions_pa.empty(), "suctions_pa must hold 1 to 64 distinct suctions, got none");
  require(spec.suctions_pa.size() <= kMaxPathPoints,
          "suctions_pa must hold at most " + std::to_string(kMaxPathPoints) + " path points, got " +
              std::to_string(spec.suctions_pa.size()));
  for (std::size_t i = 0; i < spec.suctions_pa.size(); ++i) {
    const double u = spec.suctions_pa[i];
    require(std::isfinite(u) && u > 0 && u <= 1e8,
            "suctions_pa[" + std::to_string(i) + "] must be in (0, 1e8] Pa, got " + num(u));
  }
  std::vector<double> distinct = spec.suctions_pa;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  require(distinct.size() <= kMaxDistinctSuctions,
          "suctions_pa must hold at most 64 distinct suctions (one scene table), got " + std::to_string(distinct.size()));
  require(std::isfinite(spec.pressure_pa) && spec.pressure_pa >= 100 && spec.pressure_pa <= 10e6,
          "pressure_pa must be in [100 Pa, 10 MPa], got " + num(spec.pressure_pa) + " Pa");
  require(spec.threads >= 1 && spec.threads <= 256, "threads must be in [1, 256], got " + std::to_string(spec.threads));
  require(spec.fluid.enabled, "fluid.enabled must be true: a suction path needs a liquid");
  require(spec.fluid.menisci != wet::MeniscusMode::dry,
          "fluid.menisci must be contacts_only (pseudo-wetting), all_admissible (pseudo-drying) or "
          "contacts_then_stretched, got dry");
  require(!spec.preparation.fluid.enabled, "preparation.fluid.enabled must be false: the sample is prepared dry");
  FluidSpec f = spec.fluid;
  f.suction_pa = spec.suctions_pa.front();  // unused by the path; validate the other fields
  validate(f);
  IsotropicSpec prep = spec.preparation;
  prep.pressure_pa = spec.pressure_pa;
  prep.threads = spec.threads;
  validate(prep);
#if PENDULAR_EXPERIMENTS_WET
  // The path's table before the compaction, over the size distribution's radii (the sample's lie
  // inside them), so that e.g. a suction beyond the tables' u* range fails at once.
  const dem::ParticleSizeDistribution psd = make_psd(prep.sample);
  const tables::TableSpec ts =
      fluid_table_spec(f, spec.suctions_pa, 0.5 * psd.min_diameter_m(), 0.5 * psd.max_diameter_m());
  if (const auto e = tables::validate(ts))
    throw std::invalid_argument("fluid: bridge table spec: " + e->field + ": " + e->message);
#endif
}

SwccResult run_swcc(const SwccSpec& spec, Observer& observer) {
  validate(spec);
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = spec.suctions_pa.size();
  PathObserver obs(observer, n);

  IsotropicSpec prep = spec.preparation;
  prep.pressure_pa = spec.pressure_pa;
  prep.threads = spec.threads;
  SwccResult res;
  res.preparation = run_isotropic(prep, obs);
  res.steps = res.preparation.steps;
  const auto finish = [&] {
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(res);
  };
  if (res.preparation.cancelled) {
    res.cancelled = true;
    return finish();
  }
  dem::Scene& scene = *res.preparation.scene;
  // The path is a loading stage: the material's contact friction from here on (the first
  // suction's servo re-balances the sample anyway).
  scene.settings().params.friction_coefficient = std::tan(prep.material.friction_deg * std::numbers::pi / 180.0);

  const auto& radii = scene.particles().radius;
  const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
  res.preparation.bridge_table = build_fluid_table(spec.fluid, spec.suctions_pa, *lo, *hi, spec.threads);
  const tables::BridgeTable& table = *res.preparation.bridge_table;

  const double max_rate = compaction_max_rate_per_s(prep);
  bool all_converged = res.preparation.converged;
  for (std::size_t i = 0; i < n; ++i) {
    if (observer.cancel_requested()) {
      res.cancelled = true;
      break;
    }
    obs.begin_point(i, n);
    FluidSpec f = spec.fluid;
    f.suction_pa = spec.suctions_pa[i];
    scene.set_capillary(capillary_params(f, table));
    const HoldResult h = hold_isotropic(scene, spec.pressure_pa, max_rate, prep.stress_tolerance,
                                        prep.unbalanced_threshold, prep.max_steps, prep.check_interval,
                                        "suction", obs);
    res.steps += h.steps;
    if (h.cancelled) {
      res.cancelled = true;
      break;
    }
    scene.step(true);  // a measuring step at rest
    res.steps += 1;
    SwccRecord r;
    r.suction_pa = f.suction_pa;
    const Eigen::Matrix3d s = dem::total_stress_pa(scene);
    r.p_pa = dem::mean_stress_pa(s);
    r.q_pa = s(2, 2) - 0.5 * (s(0, 0) + s(1, 1));
    r.porosity = dem::porosity(scene);
    r.coordination = dem::coordination_number(scene);
    r.unbalanced = dem::unbalanced_force_ratio(scene);
    const WetSummary w = wet_summary(scene);
    assign_wet(r, w);
    r.overlapping_menisci_fraction = w.overlapping_menisci_fraction;
    r.steps = h.steps + 1;
    r.converged = h.converged;
    all_converged = all_converged && h.converged;
    res.records.push_back(r);
  }
  res.completed = !res.cancelled && res.records.size() == n;
  res.converged = res.completed && all_converged;
  return finish();
}

}  // namespace pendular::experiments
