// BridgeTable::build: grid layout over the scene domain, node columns by direct solves, and
// refinement until a cross-validation at cell midpoints meets the accuracy target.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <mutex>
#include <numbers>

#include "tables/bridge_table.h"
#include "tables/column.h"
#include "tables/parallel.h"
#include "tables/table_data.h"
#include "tables/validation.h"

namespace pendular::tables {
namespace detail {
namespace {

constexpr double kCellTol = 1e-9;
constexpr int kBlanketNr = 8;  // the paper's data set (Section 3.1): 8 r values for u*max
constexpr int kMaxIntervalsRU = 400, kMaxIntervalsS = 256;

struct Plan {
  int nr, nu, ns;
};

// Serialises progress reports from worker threads and keeps them non-decreasing.
struct Progress {
  std::function<void(double)> fn;
  std::mutex m;
  double last = 0;
  void report(double f) {
    if (!fn) return;
    std::lock_guard<std::mutex> lock(m);
    if (f < last) return;
    last = f;
    fn(f);
  }
};

}  // namespace

TableData layout(const TableSpec& spec, double blanket_ustar_max, int nr, int nu, int ns) {
  TableData t;
  t.spec = spec;
  t.ns = ns;
  t.ax_r.n = nr;
  t.ax_u.n = nu;
  set_domain(t, blanket_ustar_max);
  const std::size_t ncol = static_cast<std::size_t>(nr) * nu;
  t.column_built.assign(ncol, 0);
  for (int i = 0; i + 1 < nr; ++i)
    for (int j = 0; j + 1 < nu; ++j)
      if (cell_intersects_domain(t, i, j, kCellTol))
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) t.column_built[t.col(i + a, j + b)] = 1;
  // Margin: extend every row (fixed u*) by two columns beyond its last one in r, and every
  // column (fixed r) by two below its first one in u*, so that the splines of cells at the
  // domain's slanted edge have interior-type slopes instead of the low-order ones of short runs.
  std::vector<std::uint8_t> grown = t.column_built;
  for (int j = 0; j < nu; ++j) {
    int last = -1;
    for (int i = 0; i < nr; ++i)
      if (t.column_built[t.col(i, j)]) last = i;
    if (last >= 0)
      for (int i = last + 1; i <= std::min(nr - 1, last + 2); ++i) grown[t.col(i, j)] = 1;
  }
  for (int i = 0; i < nr; ++i) {
    int first = -1;
    for (int j = nu - 1; j >= 0; --j)
      if (t.column_built[t.col(i, j)]) first = j;
    if (first >= 0)
      for (int j = std::max(0, first - 2); j < first; ++j) grown[t.col(i, j)] = 1;
  }
  t.column_built = std::move(grown);
  t.log_rupture.assign(ncol, 0.0);
  t.values.assign(ncol * static_cast<std::size_t>(ns), NodeValues{});
  return t;
}

std::vector<double> s_nodes(int ns) {
  std::vector<double> s(static_cast<std::size_t>(ns));
  for (int k = 0; k < ns; ++k) s[k] = (k == ns - 1) ? 1.0 : static_cast<double>(k) / (ns - 1);
  return s;
}

// Fills every built column. Returns an error message for the first (lowest index) failing
// column, empty on success.
std::string compute_columns(TableData& t, int threads, Progress& prog, double f0, double f1) {
  std::vector<std::size_t> todo;
  for (std::size_t c = 0; c < t.column_built.size(); ++c)
    if (t.column_built[c]) todo.push_back(c);
  const std::vector<double> s = s_nodes(t.ns);
  std::vector<std::string> errors(todo.size());
  std::vector<long long> solves(todo.size(), 0);
  std::vector<std::uint8_t> continued(todo.size(), 0);
  std::atomic<std::size_t> done{0};
  const bool log_fv = t.spec.blanket;
  parallel_for(todo.size(), threads, [&](std::size_t n) {
    const std::size_t c = todo[n];
    const int i = static_cast<int>(c / t.ax_u.n), j = static_cast<int>(c % t.ax_u.n);
    const Column col = compute_column(t.ax_r.value(i), t.theta_rad, t.ax_u.value(j), s);
    solves[n] = col.solves;
    if (!col.ok) {
      errors[n] = col.error;
      return;
    }
    continued[n] = !col.contact_admissible;
    t.log_rupture[c] = std::log(col.dstar_rupture);
    for (int k = 0; k < t.ns; ++k) {
      const NodeValues& v = col.values[k];
      // Blanket tables interpolate log F*, log V*: a continued node with V* <= 0 cannot be
      // represented (it has not been seen over the validated domain; reported, never guessed).
      if (log_fv && !(v[kF] > 0 && v[kV] > 0)) {
        errors[n] = "continued branch reaches V* <= 0 at r = " + std::to_string(t.ax_r.value(i)) +
                    ", u* = " + std::to_string(t.ax_u.value(j));
        return;
      }
      for (int o = 0; o < kOutputs; ++o) t.values[c * t.ns + k][o] = interpolated_of_value(log_fv, o, v[o]);
    }
    prog.report(f0 + (f1 - f0) * static_cast<double>(++done) / static_cast<double>(todo.size()));
  });
  for (long long v : solves) t.stats.solves += v;
  for (const auto& e : errors)
    if (!e.empty()) return e;
  t.stats.columns = todo.size();
  t.stats.nodes = todo.size() * static_cast<std::size_t>(t.ns);
  t.stats.continued_columns = 0;
  for (std::uint8_t v : continued) t.stats.continued_columns += v;
  return {};
}

// The (r, u*) cells meeting the domain that the admissibility mask covers in full or in part.
void count_masked_cells(TableData& t) {
  t.stats.masked_cells = t.stats.mixed_cells = 0;
  for (int i = 0; i + 1 < t.ax_r.n; ++i)
    for (int j = 0; j + 1 < t.ax_u.n; ++j) {
      const std::uint8_t c = t.cell_built[static_cast<std::size_t>(i) * (t.ax_u.n - 1) + j];
      if (!cell_intersects_domain(t, i, j, kCellTol)) continue;
      t.stats.masked_cells += c == kCellMasked;
      t.stats.mixed_cells += c == kCellMixed;
    }
}

double blanket_ustar_max(const TableSpec& spec, int threads) {
  // Largest u* over the 8 r values at which the contact bridge's mean filling angle reaches 1
  // degree (it decreases with u*); bisection in log u* on [1, 2e4], capped at 2e4.
  const double theta = spec.theta_deg * std::numbers::pi / 180.0, one_deg = std::numbers::pi / 180.0;
  const double q = spec.rmax_m / spec.rmin_m;
  std::vector<double> found(kBlanketNr, 0.0);
  parallel_for(kBlanketNr, threads, [&](std::size_t i) {
    const double r = 1 + (q - 1) * static_cast<double>(i) / (kBlanketNr - 1);
    double lo = 0, hi = std::log(2e4);
    if (contact_mean_filling_angle(r, theta, 2e4) > one_deg) {
      found[i] = 2e4;
      return;
    }
    for (int it = 0; it < 40; ++it) {
      const double m = 0.5 * (lo + hi);
      const double a = contact_mean_filling_angle(r, theta, std::exp(m));
      if (a > one_deg) lo = m; else hi = m;  // a failed solve (a < 0) counts as "below"
    }
    found[i] = std::exp(hi);
  });
  return *std::max_element(found.begin(), found.end());
}

}  // namespace detail

std::optional<BridgeTable> BridgeTable::build(const TableSpec& spec, int threads,
                                              std::function<void(double)> progress,
                                              InputError* error, BuildFailure* failure) {
  return build_limited(spec, threads, std::move(progress), error, failure, detail::kMaxRounds);
}

std::optional<BridgeTable> BridgeTable::build_limited(const TableSpec& spec, int threads,
                                                      std::function<void(double)> progress,
                                                      InputError* error, BuildFailure* failure,
                                                      int max_rounds) {
  using namespace detail;
  const auto t0 = std::chrono::steady_clock::now();
  auto fail = [&](BuildFailure why, InputError e) -> std::optional<BridgeTable> {
    if (error) *error = std::move(e);
    if (failure) *failure = why;
    return std::nullopt;
  };
  if (failure) *failure = BuildFailure::none;
  if (auto e = validate(spec)) return fail(BuildFailure::invalid_input, *e);
  const int nt = resolve_threads(threads);
  Progress prog;
  prog.fn = std::move(progress);
  const double tau = spec.rel_accuracy;
  const double umax_blanket = spec.blanket ? blanket_ustar_max(spec, nt) : 0.0;
  Plan plan{5, 5, 9};
  TableData t;
  Validation v;
  long long solves = 0;
  int round = 0;
  bool met = false;
  for (;; ++round) {
    t = layout(spec, umax_blanket, plan.nr, plan.nu, plan.ns);
    const double f0 = static_cast<double>(round) / (kMaxRounds + 1);
    const double f1 = static_cast<double>(round + 1) / (kMaxRounds + 1);
    if (std::string e = compute_columns(t, nt, prog, f0, f0 + 0.5 * (f1 - f0)); !e.empty())
      return fail(BuildFailure::solver, InputError{"", e});
    solves += t.stats.solves;
    finalize(t);
    v = validate_table(t, nt);
    solves += v.solves;
    prog.report(f1);
    t.stats.max_rel_err = v.err_centre;
    t.stats.validation_points = v.centre_points;
    const double goal = 0.3 * tau;
    met = v.err_centre <= 0.5 * tau;
    if (met || round >= max_rounds) break;
    // Interpolation error ~ h^4 per direction: scale each direction's interval count by
    // (error / goal)^(1/4), with 5% margin, at most 3x per round (the pilot grid is coarse, so
    // its errors may not be asymptotic yet); always at least one more interval when refining.
    auto grow = [&](int n, double e, int cap) {
      const int iv = n - 1;
      const double f = std::min(3.0, std::pow(e / goal, 0.25) * 1.05);
      const int want = static_cast<int>(std::ceil(iv * f));
      return std::min(cap, std::max(iv + 1, want)) + 1;
    };
    const int cap_u = kMaxIntervalsRU;
    Plan next = plan;
    if (v.err_s > goal) next.ns = grow(plan.ns, v.err_s, kMaxIntervalsS);
    if (v.err_r > goal) next.nr = grow(plan.nr, v.err_r, kMaxIntervalsRU);
    if (v.err_u > goal) next.nu = grow(plan.nu, v.err_u, cap_u);
    if (next.nr == plan.nr && next.nu == plan.nu && next.ns == plan.ns) {
      // Each direction is fine alone but their sum is not: refine the worst one.
      const double e = v.err_centre * goal / (0.5 * tau);
      if (v.err_r >= v.err_u && v.err_r >= v.err_s) next.nr = grow(plan.nr, e, kMaxIntervalsRU);
      else if (v.err_u >= v.err_s) next.nu = grow(plan.nu, e, cap_u);
      else next.ns = grow(plan.ns, e, kMaxIntervalsS);
    }
    if (next.nr == plan.nr && next.nu == plan.nu && next.ns == plan.ns) break;  // at the caps
    plan = next;
  }
  if (!met) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "rel_accuracy %.3g not reached: the validation error is %.3g after %d refinements "
                  "(grid %d x %d x %d, the refinement caps)%s",
                  tau, v.err_centre, round, t.ax_r.n, t.ax_u.n, t.ns,
                  "; ask for a larger rel_accuracy");
    return fail(BuildFailure::target_not_met, InputError{"rel_accuracy", buf});
  }
  t.stats.mask_points = v.mask.points;
  t.stats.mask_mismatches = v.mask.mismatches;
  t.stats.mask_band_deg = v.mask.band_rad * 180.0 / std::numbers::pi;
  count_masked_cells(t);
  t.stats.refinements = round;
  t.stats.solves = solves;
  t.stats.threads = nt;
  t.stats.nr = t.ax_r.n;
  t.stats.nu = t.ax_u.n;
  t.stats.ns = t.ns;
  t.stats.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  prog.report(1.0);
  return BridgeTable(std::make_shared<const TableData>(std::move(t)));
}

}  // namespace pendular::tables
