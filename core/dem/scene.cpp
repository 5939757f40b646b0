#include "dem/scene.h"
#include "dem/scene_state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "dem/force_kernel.h"
#include "dem/fused_integration.h"
#include "dem/integrate.inc"
#include "dem/law/laws.h"
#if PENDULAR_DEM_WET
#include "capillary/capillary_pair.h"
#include "capillary/interaction_range.h"
#endif

namespace pendular::dem {

Scene::Scene(Particles particles, PeriodicCell cell, SceneSettings settings)
    : particles_(std::move(particles)), cell_(std::move(cell)), settings_(settings) {
  if (particles_.size() == 0) throw std::invalid_argument("scene needs at least one particle");
  settings_.threads = std::max(1, settings_.threads);
  simd_ = resolve(settings_.simd);
  if (!cpu_supports(simd_))
    throw std::invalid_argument(std::string("scene simd: this CPU has no ") + to_string(simd_) +
                                " lanes (use automatic, or one of the sets it has)");
  kernels_ = &detail::kernel_table(simd_);
  if (settings_.neighbor.skin_m <= 0.0) {
    const double rmin = *std::min_element(particles_.radius.begin(), particles_.radius.end());
    settings_.neighbor.skin_m = 0.4 * rmin;
  }
  dt_ = settings_.timestep_s > 0.0 ? settings_.timestep_s : settings_.timestep_safety * critical_timestep_s();
  apply_capillary(settings_.capillary);  // before the first rebuild: it may widen the list
  rebuild_neighbors();
}

Scene::Scene(SceneState st) : settings_(st.settings) {
  if (const std::string why = check_scene_state(st); !why.empty())
    throw std::invalid_argument("scene state: " + why);
  particles_ = std::move(st.particles);
  cell_ = PeriodicCell(st.cell_h);
  cell_.set_velocity_gradient(st.velocity_gradient);
  settings_.threads = std::max(1, settings_.threads);
  simd_ = resolve(settings_.simd);
  if (!cpu_supports(simd_))
    throw std::invalid_argument(std::string("scene simd: this CPU has no ") + to_string(simd_) +
                                " lanes (use automatic, or one of the sets it has)");
  kernels_ = &detail::kernel_table(simd_);
  dt_ = st.timestep_s;
  time_ = st.time_s;
  steps_ = st.steps;
  measure_ = st.measure;
  // The state's neighbour settings are the ones its list was built with: kept as they are (a wet
  // law's range is already in them; apply_capillary only raises it to the same value).
  const NeighborSettings neighbor = settings_.neighbor;
  apply_capillary(settings_.capillary);
  if (settings_.neighbor.range_factor != neighbor.range_factor)
    throw std::invalid_argument("scene state: its neighbour range does not match its capillary table's");
  settings_.neighbor = neighbor;
  pairs_.restore(std::move(st.pairs), particles_, settings_.neighbor);
}

SceneState Scene::state() const {
  SceneState st;
  st.particles = particles_;
  st.cell_h = cell_.h();
  st.velocity_gradient = cell_.velocity_gradient();
  st.settings = settings_;
  st.timestep_s = dt_;
  st.time_s = time_;
  st.steps = steps_;
  st.pairs = pairs_.state_copy();
  st.measure = measure_;
  return st;
}

void Scene::apply_capillary(std::optional<capillary::CapillaryParams> params) {
  if (!params || params->mode == capillary::MeniscusMode::dry) {
    capillary_.reset();
    settings_.capillary = params;
    settings_.neighbor.menisci = false;
    settings_.neighbor.range_for_menisci_only = false;
    return;
  }
#if PENDULAR_DEM_WET
  if (const auto e = capillary::validate(*params))
    throw std::invalid_argument("scene capillary parameters: " + e->field + ": " + e->message);
  if (const auto e = capillary::check_radii(*params, particles_.radius))
    throw std::invalid_argument("scene capillary parameters: " + *e);
  settings_.neighbor.range_factor =
      std::max(settings_.neighbor.range_factor, capillary::interaction_range_factor(params->mode, *params->table));
  capillary_ = params;
  settings_.capillary = params;
  settings_.neighbor.menisci = true;
  // Only all_admissible forms menisci at a distance: the history modes list pairs beyond contact
  // plus skin only while they hold one (fewer pairs; the same forces, tested).
  settings_.neighbor.range_for_menisci_only = params->mode != capillary::MeniscusMode::all_admissible;
#else
  throw std::invalid_argument("scene capillary parameters: this build has no core/wet (PENDULAR_CORE_PARTS)");
#endif
}

void Scene::set_capillary(std::optional<capillary::CapillaryParams> params) {
  apply_capillary(std::move(params));
  rebuild_neighbors();
}

double Scene::critical_timestep_s() const {
  return detail::with_law(settings_.law, settings_.rolling, [&]<class Law, int>() {
    double best = INFINITY;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      best = std::min(best, Law::NormalModel::critical_timestep_s(settings_.params, particles_.radius[i],
                                                                  particles_.mass(i)));
    return best;
  });
}

void Scene::forget_lookup_caches() { std::fill(pairs_.bridge.begin(), pairs_.bridge.end(), BridgeCache{}); }

void Scene::rebuild_neighbors() {
  // Laws with pair damping or a rolling dashpot read the pairs' reduced masses.
  settings_.neighbor.reduced_mass =
      detail::with_law(settings_.law, settings_.rolling, []<class Law, int>() { return Law::kNeedsMass; });
  settings_.neighbor.rolling = settings_.rolling != RollingModel::none;
  pairs_.rebuild(particles_, cell_, settings_.neighbor, settings_.threads);
  kin_valid_ = false;  // wrapped and sorted
  masses_stale_ = false;
}

void Scene::refresh_pair_constants() {
  const PairConstantsKey key{static_cast<std::int64_t>(pairs_.rebuild_count), settings_.law, settings_.rolling,
                             settings_.params};
  if (key == pair_constants_for_) return;
  detail::with_law(settings_.law, settings_.rolling, [&]<class Law, int>() {
    const std::size_t np = pairs_.pairs.size();
    const bool radius = Law::kNeedsReducedRadius, damping = Law::kCachesRollingDamping;
    const bool mass = masses_stale_ && pairs_.reduced_mass.size() == np;
    pairs_.reduced_radius.resize(radius ? np : 0);
    pairs_.rolling_damping.resize(damping ? np : 0);
    if (!radius && !damping && !mass) return;
    const Particles& p = particles_;
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t i = pairs_.pairs[q].i, j = pairs_.pairs[q].j;
      const auto c = Law::pair_constants(settings_.params, p.radius[i], p.radius[j], p.inv_mass[i], p.inv_mass[j]);
      if (radius) pairs_.reduced_radius[q] = c.reduced_radius;
      if (damping) pairs_.rolling_damping[q] = c.rolling_damping;
      if (mass) pairs_.reduced_mass[q] = c.meff;
    }
  });
  pair_constants_for_ = key;
  masses_stale_ = false;
}

std::size_t chunk_count(std::size_t particles, std::size_t particles_per_chunk) {
  return std::clamp<std::size_t>(particles / std::max<std::size_t>(1, particles_per_chunk), 1, kMaxChunks);
}

void Scene::make_chunks() {
  const std::size_t n = particles_.size(), np = pairs_.pairs.size();
  const std::size_t nc = chunk_count(n, settings_.particles_per_chunk);
  const std::uint32_t* first = pairs_.first.data();
  Chunks& ch = chunks_;
  ch.bounds.assign(nc + 1, n);
  ch.bounds[0] = 0;
  for (std::size_t c = 1; c < nc; ++c)
    ch.bounds[c] =
        static_cast<std::size_t>(std::lower_bound(first, first + n, static_cast<std::uint32_t>(np * c / nc)) - first);
  // Slots in pair order: a pair whose partner lies beyond its row's chunk (the half list has
  // j > i: a later chunk, never an earlier one).
  ch.slot_of.assign(np, detail::kNoSlot);
  ch.slot_base.assign(nc + 1, 0);
  std::vector<std::uint32_t> count(n + 1, 0);
  std::uint32_t next = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    ch.slot_base[c] = next;
    const std::size_t hi = ch.bounds[c + 1];
    for (std::uint32_t q = first[ch.bounds[c]]; q < first[hi]; ++q) {
      const std::uint32_t j = pairs_.packed[q] & PairList::kIndexMask;
      if (j < hi) continue;
      ch.slot_of[q] = next++;
      ++count[j + 1];
    }
  }
  ch.slot_base[nc] = next;
  // Per target particle, its slots (CSR over the targets only).
  ch.halo_targets.clear();
  ch.halo_first.assign(1, 0);
  std::vector<std::uint32_t> target_index(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    if (count[p + 1] == 0) continue;
    target_index[p] = static_cast<std::uint32_t>(ch.halo_targets.size());
    ch.halo_targets.push_back(static_cast<std::uint32_t>(p));
    ch.halo_first.push_back(ch.halo_first.back() + count[p + 1]);
  }
  ch.halo_list.assign(next, 0);
  std::vector<std::uint32_t> fill(ch.halo_first.begin(), ch.halo_first.end() - 1);
  for (std::uint32_t q = 0; q < np; ++q) {
    if (ch.slot_of[q] == detail::kNoSlot) continue;
    const std::uint32_t j = pairs_.packed[q] & PairList::kIndexMask;
    ch.halo_list[fill[target_index[j]]++] = ch.slot_of[q];  // q ascending: each target's slots ascending
  }
  ch.slots.assign(detail::kSlotDoubles * next, 0.0);
  ch.build = pairs_.rebuild_count;
}

void Scene::make_deferred(int threads) {
  Chunks& ch = chunks_;
  const std::size_t nc = ch.bounds.size() - 1, nt = static_cast<std::size_t>(threads);
  const auto owner = [&](std::size_t c) {  // the thread of chunk c: chunks [nc t / nt, nc (t+1) / nt)
    std::size_t t = c * nt / nc;
    while (nc * (t + 1) / nt <= c) ++t;
    while (nc * t / nt > c) --t;
    return t;
  };
  std::vector<std::size_t> slot_thread(ch.slot_base[nc]);
  for (std::size_t c = 0; c < nc; ++c)
    for (std::uint32_t s = ch.slot_base[c]; s < ch.slot_base[c + 1]; ++s) slot_thread[s] = owner(c);
  ch.deferred.assign(nc, {});
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t t = owner(c);
    auto& runs = ch.deferred[c];
    const auto b0 = std::lower_bound(ch.halo_targets.begin(), ch.halo_targets.end(), ch.bounds[c]);
    for (auto it = b0; it != ch.halo_targets.end() && *it < ch.bounds[c + 1]; ++it) {
      const std::size_t a = static_cast<std::size_t>(it - ch.halo_targets.begin()), p = *it;
      bool other = false;
      for (std::uint32_t k = ch.halo_first[a]; k < ch.halo_first[a + 1] && !other; ++k)
        other = slot_thread[ch.halo_list[k]] != t;
      if (!other) continue;
      if (!runs.empty() && runs.back().second == p) {
        ++runs.back().second;
      } else {
        runs.emplace_back(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p + 1));
      }
    }
  }
  ch.deferred_threads = threads;
  ch.deferred_build = ch.build;
}

void Scene::refresh_kin() {
  const Particles& P = particles_;
  const std::size_t n = P.size();
  kin_storage_.resize(detail::kKinStride * n + 4);  // room to start at a 32-byte boundary
  double* k = kin_storage_.data();
  while (reinterpret_cast<std::uintptr_t>(k) % 32 != 0) ++k;
  kin_ = k;
  detail::write_kin(P, kin_, 0, n);
  kin_valid_ = true;
}

std::size_t Scene::index_of(std::uint32_t id) const {
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.id[i] == id) return i;
  }
  throw std::out_of_range("no particle with this id");
}

void Scene::run(std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) step(false);
}

using detail::StepConsts;

// What one step works on, beyond the scene's members: the kernels' inputs and constants, and the
// per-chunk results that the reduction sums in chunk order.
struct Scene::StepWork {
  detail::ForceInputs in;
  detail::ForceOutputs out;
  StepConsts consts;
  detail::HaloView halo;
  double* kin = nullptr;
  bool measure = false;
  bool fuse = false;  // dry unmeasured: the blocked kernel integrates (FusedIntegration)
  std::vector<detail::RowSums> sums;
  std::vector<detail::FusedIntegration> fused;
  std::vector<double> max_u2, force_sum;
};

detail::ForceInputs Scene::force_inputs() {
  Particles& P = particles_;
  detail::ForceInputs in;
  in.x = P.x.data(); in.y = P.y.data(); in.z = P.z.data();
  in.vx = P.vx.data(); in.vy = P.vy.data(); in.vz = P.vz.data();
  in.wx = P.wx.data(); in.wy = P.wy.data(); in.wz = P.wz.data();
  in.radius = P.radius.data(); in.inv_mass = P.inv_mass.data();
  // The lanes that read the kinematics copy (AVX-512; blocked steps, measuring or not: dry above the
  // table's blocked_min_pairs, wet always, unless PairKernel::scalar) get it refreshed; the scalar
  // rows do not read it, and a scene that runs only them keeps none.
  const bool kin_wanted = kernels_->reads_kinematics_records &&
                          (capillary() != nullptr ? settings_.pair_kernel != PairKernel::scalar
                                                  : settings_.pair_kernel == PairKernel::blocked ||
                                                        (settings_.pair_kernel == PairKernel::automatic &&
                                                         pairs_.pairs.size() >= kernels_->blocked_min_pairs));
  if (!kin_wanted) {
    kin_valid_ = false;
  } else if (!kin_valid_) {
    refresh_kin();
  }
  in.kin = kin_wanted ? kin_ : nullptr;
  in.first = pairs_.first.data();
  in.packed = pairs_.packed.data();
  in.owner = pairs_.owner.data();
  in.reduced_mass = pairs_.reduced_mass.size() == pairs_.pairs.size() ? pairs_.reduced_mass.data() : nullptr;
  refresh_pair_constants();
  in.reduced_radius = pairs_.reduced_radius.empty() ? nullptr : pairs_.reduced_radius.data();
  in.rolling_damping = pairs_.rolling_damping.empty() ? nullptr : pairs_.rolling_damping.data();
  in.state = pairs_.state.data();
  in.rolling = settings_.rolling != RollingModel::none ? pairs_.rolling.data() : nullptr;
  const Eigen::Matrix3d& h = cell_.h();
  for (std::uint32_t c = 0; c < 27; ++c) {
    const auto s = image_shift(c);
    const Eigen::Vector3d v = h * Eigen::Vector3d(s[0], s[1], s[2]);
    in.shift[c] = {v[0], v[1], v[2]};
    in.shift_x[c] = v[0];
    in.shift_y[c] = v[1];
    in.shift_z[c] = v[2];
  }
  const Eigen::Matrix3d& lg = cell_.velocity_gradient();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.l[3 * r + c] = lg(r, c);
  in.params = settings_.params;
  in.dt_s = dt_;
  in.capillary = capillary();
  in.meniscus = in.capillary != nullptr ? pairs_.meniscus.data() : nullptr;
  in.bridge = in.capillary != nullptr ? pairs_.bridge.data() : nullptr;
  in.lookup_apart = in.capillary != nullptr && in.capillary->mode == capillary::MeniscusMode::all_admissible;
  in.pair_kernel = settings_.pair_kernel;
  in.law = detail::law_index(settings_.law, settings_.rolling);
  in.kernels = kernels_;
  in.slot_of = chunks_.slot_of.data();
  in.slots = chunks_.slots.data();
  return in;
}

StepConsts Scene::step_consts() const {
  StepConsts k;
  k.dt = dt_;
  k.alpha = settings_.local_damping;
  const Eigen::Matrix3d& lg = cell_.velocity_gradient();
  const Eigen::Matrix3d mn = (Eigen::Matrix3d::Identity() + lg * dt_) * pairs_.deformation_since_build(cell_);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      k.l[3 * r + c] = lg(r, c);
      k.m[3 * r + c] = mn(r, c);
    }
  return k;
}

// Thread t of nt: chunks [nc t / nt, nc (t + 1) / nt) (whole chunks, so no sum depends on nt): their
// rows, then, after the barrier, their halo and their integration.
void Scene::pair_phase(StepWork& w, int t, int nt) {
  const Chunks& ch = chunks_;
  const std::vector<std::size_t>& cb = ch.bounds;
  const std::size_t nc = cb.size() - 1;
  const detail::ForceOutputs& out = w.out;
  const std::size_t c0 = nc * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
  const std::size_t c1 = nc * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
  for (std::size_t c = c0; c < c1; ++c) {
    const std::size_t lo = cb[c], hi = cb[c + 1];
    for (double* a : {out.fx, out.fy, out.fz, out.tx, out.ty, out.tz}) std::fill(a + lo, a + hi, 0.0);
    // Slots of pairs apart are not written by every kernel path: zero for a pair without force.
    std::fill(chunks_.slots.begin() + static_cast<std::ptrdiff_t>(detail::kSlotDoubles * ch.slot_base[c]),
              chunks_.slots.begin() + static_cast<std::ptrdiff_t>(detail::kSlotDoubles * ch.slot_base[c + 1]), 0.0);
    detail::FusedIntegration& fi = w.fused[c];
    if (w.fuse) {
      fi.integrate = kernels_->integrate;
      fi.particles = &particles_;
      fi.pairs = &pairs_;
      fi.consts = &w.consts;
      fi.kin = w.kin;
      fi.halo = &w.halo;
      fi.deferred = ch.deferred[c].data();
      fi.ndeferred = ch.deferred[c].size();
    }
    detail::accumulate_rows(w.measure, w.in, out, lo, hi, hi, w.sums[c], w.fuse ? &fi : nullptr);
  }
  if (nt > 1) {
#pragma omp barrier
  }
  if (w.in.capillary != nullptr) {  // every thread sees the same flags after the barrier
    for (std::size_t c = 0; c < nc; ++c)
      if (w.sums[c].domain_error) return;
  }
  const auto add_halo = [&](std::size_t lo, std::size_t hi) {
    detail::add_halo(w.halo, out.fx, out.fy, out.fz, out.tx, out.ty, out.tz, lo, hi);
  };
  const detail::IntegrateFn integrate = kernels_->integrate;
  for (std::size_t c = c0; c < c1; ++c) {
    const detail::FusedIntegration& fi = w.fused[c];
    if (!fi.done) {
      add_halo(cb[c], cb[c + 1]);
      integrate(particles_, pairs_, w.consts, cb[c], cb[c + 1], w.measure, w.kin, w.max_u2[c], w.force_sum[c]);
    } else {
      double u2 = fi.max_u2, unused = 0.0;
      for (std::size_t r = 0; r < fi.ndeferred; ++r) {
        double m = 0.0;
        add_halo(fi.deferred[r].first, fi.deferred[r].second);
        integrate(particles_, pairs_, w.consts, fi.deferred[r].first, fi.deferred[r].second, false, w.kin, m, unused);
        u2 = std::max(u2, m);
      }
      w.max_u2[c] = u2;
    }
  }
}

double Scene::reduce(const StepWork& w) {
  const Particles& P = particles_;
  if (w.in.capillary != nullptr) {
    for (const detail::RowSums& r : w.sums) {  // chunk order: the first pair in row order
      if (!r.domain_error) continue;
#if PENDULAR_DEM_WET
      std::string why = capillary::pair_domain_error(*w.in.capillary, P.radius[r.error_i], P.radius[r.error_j],
                                                     P.id[r.error_i], P.id[r.error_j]);
      if (why.empty())  // at the table's boundary tolerance: still not a silent zero
        why = "capillary pair (particles " + std::to_string(P.id[r.error_i]) + ", " +
              std::to_string(P.id[r.error_j]) + ") failed the bridge table lookup";
      throw std::runtime_error(why);
#endif
    }
  }
  if (w.measure) {
    measure_ = StepMeasure{};
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const detail::RowSums& r : w.sums) {  // chunk order
      for (int c = 0; c < 9; ++c) m(c / 3, c % 3) += r.moment[c];
      measure_.affine_stiffness_n_m += Eigen::Vector3d(r.stiffness[0], r.stiffness[1], r.stiffness[2]);
      measure_.contacts += r.contacts;
      measure_.contact_force_sum_n += r.force_sum;
      measure_.elastic_energy_j += r.energy;
    }
    // Measure::normal_stresses: the off-diagonal moments were not summed (not by every path).
    const auto unmeasured_shear = [&](Eigen::Matrix3d& t) {
      if (w.in.measure_shear) return;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (a != b) t(a, b) = std::numeric_limits<double>::quiet_NaN();
    };
    unmeasured_shear(m);
    measure_.stress.add(ForceType::kContact, m);
    if (w.in.capillary != nullptr) {
      Eigen::Matrix3d mc = Eigen::Matrix3d::Zero();
      for (const detail::RowSums& r : w.sums) {
        for (int c = 0; c < 9; ++c) mc(c / 3, c % 3) += r.capillary_moment[c];
        measure_.menisci += r.menisci;
      }
      unmeasured_shear(mc);
      measure_.stress.add(ForceType::kCapillary, mc);
    }
  }
  double u2 = 0.0, f_total = 0.0;
  for (std::size_t c = 0; c < w.max_u2.size(); ++c) {
    u2 = std::max(u2, w.max_u2[c]);
    f_total += w.force_sum[c];
  }
  if (w.measure) measure_.net_force_sum_n = f_total;
  return u2;
}

// inputs, partition (the chunks of this list build), the per-thread pair phase, the reduction.
void Scene::step(Measure m) {
  const bool measure = m != Measure::none;
  // A rolling model switched on through settings() after construction: its springs exist from the
  // next list build on, so build now.
  if (settings_.rolling != RollingModel::none && pairs_.rolling.size() != pairs_.pairs.size()) rebuild_neighbors();
  if (chunks_.build != pairs_.rebuild_count) make_chunks();
  const int nt = settings_.threads;
  StepWork w;
  w.measure = measure;
  w.in = force_inputs();
  w.in.measure_shear = m == Measure::full;
  w.kin = w.in.kin != nullptr ? kin_ : nullptr;  // the same copy, writable for the integration
  w.consts = step_consts();
  Particles& P = particles_;
  w.out = detail::ForceOutputs{P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data()};
  const Chunks& ch = chunks_;
  w.halo = detail::HaloView{ch.halo_targets.data(), ch.halo_targets.size(), ch.halo_first.data(), ch.halo_list.data(),
                            ch.slots.data()};
  const std::size_t nc = ch.bounds.size() - 1;
  w.sums.assign(nc, detail::RowSums{});
  w.fused.assign(nc, detail::FusedIntegration{});
  w.max_u2.assign(nc, 0.0);
  w.force_sum.assign(nc, 0.0);
  // Dry unmeasured steps integrate inside the kernel (FusedIntegration), but for the particles
  // with a slot from another thread's chunk; a wet step integrates after the pair phase, which
  // may stop it (an out-of-table pair must not advance the scene).
  w.fuse = !measure && w.in.capillary == nullptr;
  if (w.fuse && (ch.deferred_build != ch.build || ch.deferred_threads != nt)) make_deferred(nt);
  if (nt == 1) {
    pair_phase(w, 0, 1);
  } else {
#pragma omp parallel num_threads(nt)
    pair_phase(w, omp_get_thread_num(), nt);
  }
  const double u2 = reduce(w);
  cell_.advance(dt_);
  time_ += dt_;
  ++steps_;
  if (pairs_.needs_rebuild(u2, cell_, settings_.neighbor)) rebuild_neighbors();
}

}  // namespace pendular::dem
