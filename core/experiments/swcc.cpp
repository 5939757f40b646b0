#include "experiments/swcc.h"
#include "experiments/validate.h"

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
  void on_record(const dem::Scene& scene, const RecordPoint& r) override {
    RecordPoint out = r;
    if (index_ > 0 && !r.at_rest) out.phase = phase_;
    inner_.on_record(scene, out);
  }

 private:
  Observer& inner_;
  double points_;
  std::size_t index_ = 0;
  std::string phase_;
  double last_ = 0.0;
};

}  // namespace

void validate(const SwccSpec& spec) {
  if (auto e = check(spec)) throw_field_error(*e);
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
    scene.set_capillary(capillary_params(f, res.preparation.bridge_table));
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
    const std::string phase = "suction " + std::to_string(i + 1) + "/" + std::to_string(n);
    observer.on_record(scene, {phase, 0.0, true, i + 1 == n});
  }
  res.completed = !res.cancelled && res.records.size() == n;
  res.converged = res.completed && all_converged;
  return finish();
}

}  // namespace pendular::experiments
