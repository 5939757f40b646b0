#include "dem/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "dem/contact_law.h"
#include "dem/force_kernel.h"
#include "dem/integrate.inc"
#if PENDULAR_DEM_WET
#include "wet/capillary_pair.h"
#include "wet/interaction_range.h"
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
  if (settings_.neighbor.skin_m <= 0.0) {
    const double rmin = *std::min_element(particles_.radius.begin(), particles_.radius.end());
    settings_.neighbor.skin_m = 0.4 * rmin;
  }
  dt_ = settings_.timestep_s > 0.0 ? settings_.timestep_s : settings_.timestep_safety * critical_timestep_s();
  apply_capillary(settings_.capillary);  // before the first rebuild: it may widen the list
  rebuild_neighbors();
}

void Scene::apply_capillary(std::optional<wet::CapillaryParams> params) {
  if (!params || params->mode == wet::MeniscusMode::dry) {
    capillary_.reset();
    settings_.capillary = params;
    settings_.neighbor.menisci = false;
    settings_.neighbor.range_for_menisci_only = false;
    return;
  }
#if PENDULAR_DEM_WET
  if (const auto e = wet::validate(*params))
    throw std::invalid_argument("scene capillary parameters: " + e->field + ": " + e->message);
  if (const auto e = wet::check_radii(*params, particles_.radius))
    throw std::invalid_argument("scene capillary parameters: " + *e);
  settings_.neighbor.range_factor =
      std::max(settings_.neighbor.range_factor, wet::interaction_range_factor(params->mode, *params->table));
  capillary_ = params;
  settings_.capillary = params;
  settings_.neighbor.menisci = true;
  // Only all_admissible forms menisci at a distance: the history modes list pairs beyond contact
  // plus skin only while they hold one (fewer pairs; the same forces, tested).
  settings_.neighbor.range_for_menisci_only = params->mode != wet::MeniscusMode::all_admissible;
#else
  throw std::invalid_argument("scene capillary parameters: this build has no core/wet (PENDULAR_CORE_PARTS)");
#endif
}

void Scene::set_capillary(std::optional<wet::CapillaryParams> params) {
  apply_capillary(std::move(params));
  rebuild_neighbors();
}

double Scene::critical_timestep_s() const {
  double best = INFINITY;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = particles_.radius[i];
    const double k = settings_.law == LawKind::kPaper ? YoungStiffness::physics(settings_.params, r, r).kn_n_per_m
                                                      : ConstantStiffness::physics(settings_.params, r, r).kn_n_per_m;
    best = std::min(best, std::sqrt(3.0 * particles_.mass(i) / (4.0 * std::numbers::pi * k)));
  }
  return best;
}

void Scene::forget_lookup_caches() { std::fill(pairs_.bridge.begin(), pairs_.bridge.end(), BridgeCache{}); }

void Scene::rebuild_neighbors() {
  settings_.neighbor.reduced_mass = settings_.law == LawKind::kPeer;  // the law with pair damping
  pairs_.rebuild(particles_, cell_, settings_.neighbor, settings_.threads);
  kin_valid_ = false;  // wrapped and sorted
}

void Scene::find_deferred(const std::vector<std::size_t>& bounds) {
  const std::size_t n = particles_.size();
  const int nt = static_cast<int>(bounds.size()) - 1;
  std::vector<char> read_by_other(n, 0);
  for (int t = 0; t < nt; ++t) {
    for (std::size_t i = bounds[t]; i < bounds[t + 1]; ++i) {
      for (std::uint32_t q = pairs_.first[i]; q < pairs_.first[i + 1]; ++q) {
        const std::uint32_t j = pairs_.packed[q] & PairList::kIndexMask;
        if (j >= bounds[t + 1]) read_by_other[j] = 1;
      }
    }
  }
  deferred_.assign(nt, {});
  for (int t = 0; t < nt; ++t) {
    for (std::size_t i = bounds[t]; i < bounds[t + 1]; ++i) {
      if (!read_by_other[i]) continue;
      auto& runs = deferred_[t];
      if (!runs.empty() && runs.back().second == i) {
        ++runs.back().second;
      } else {
        runs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1));
      }
    }
  }
  deferred_build_ = pairs_.rebuild_count;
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

namespace {

using detail::StepConsts;

// The integration for a scene's lanes: the AVX2 build of integrate.inc for avx2 and avx512 (the
// same source, so the same bits), the portable one for sse2.
detail::FusedIntegration::Integrate integrator(Simd simd) {
  return simd == Simd::sse2 ? &detail::integrate_range_impl : &detail::integrate_range_avx2;
}

}  // namespace

void Scene::step(bool measure) {
  Particles& P = particles_;
  const std::size_t n = P.size();
  const int nt = settings_.threads;
  detail::ForceInputs in;
  in.x = P.x.data(); in.y = P.y.data(); in.z = P.z.data();
  in.vx = P.vx.data(); in.vy = P.vy.data(); in.vz = P.vz.data();
  in.wx = P.wx.data(); in.wy = P.wy.data(); in.wz = P.wz.data();
  in.radius = P.radius.data(); in.inv_mass = P.inv_mass.data();
  // The blocked kernels' AVX-512 lanes (unmeasured steps: dry above blocked_min_pairs(), wet
  // always) read the kinematics copy; the other lanes and the scalar kernel (measuring steps) do
  // not, and a scene that runs only them keeps none (a protocol that measures every step).
  const bool avx512 = simd_ == Simd::avx512;
  const bool kin_wanted = avx512 && !measure && (capillary() != nullptr || settings_.dry_kernel == DryKernel::blocked ||
                                     (settings_.dry_kernel == DryKernel::automatic &&
                                      pairs_.pairs.size() >= detail::blocked_min_pairs(simd_)));
  if (!kin_wanted) {
    kin_valid_ = false;
  } else if (!kin_valid_) {
    refresh_kin();
  }
  double* const kin = kin_wanted ? kin_ : nullptr;
  in.kin = kin;
  in.first = pairs_.first.data();
  in.packed = pairs_.packed.data();
  in.owner = pairs_.owner.data();
  in.reduced_mass = pairs_.reduced_mass.size() == pairs_.pairs.size() ? pairs_.reduced_mass.data() : nullptr;
  in.state = pairs_.state.data();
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
  in.lookup_apart = in.capillary != nullptr && in.capillary->mode == wet::MeniscusMode::all_admissible;
  in.dry_kernel = static_cast<int>(settings_.dry_kernel);
  in.simd = simd_;
  const detail::FusedIntegration::Integrate integrate_range = integrator(simd_);
  const detail::KernelLaw law = settings_.law == LawKind::kPaper ? detail::KernelLaw::kPaper : detail::KernelLaw::kPeer;

  std::vector<detail::RowSums> sums(nt);
  const std::size_t np = pairs_.pairs.size();
  StepConsts k;
  k.dt = dt_;
  k.alpha = settings_.local_damping;
  {
    const Eigen::Matrix3d mn = (Eigen::Matrix3d::Identity() + lg * dt_) * pairs_.deformation_since_build(cell_);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        k.l[3 * r + c] = lg(r, c);
        k.m[3 * r + c] = mn(r, c);
      }
  }
  std::vector<double> max_u2(nt, 0.0), fsum(nt, 0.0);

  // Ownership: thread t owns rows (and particles) [bounds[t], bounds[t+1]), split by pair count.
  // In the half list j > i, and particles are in bin order, so partners nearly always fall in the
  // owner's range or just above it; those above go to a short per-thread list applied by their
  // owner after a barrier, in fixed thread order (reproducible for a given thread count).
  std::vector<std::size_t> bounds(nt + 1, n);
  bounds[0] = 0;
  for (int t = 1; t < nt; ++t) {
    bounds[t] = static_cast<std::size_t>(
        std::lower_bound(in.first, in.first + n, static_cast<std::uint32_t>(np * t / nt)) - in.first);
  }
  if (static_cast<int>(foreign_.size()) != nt) foreign_.assign(nt, {});
  // Dry unmeasured steps integrate inside the kernel (FusedIntegration); a wet step integrates
  // after the pair phase, which may stop it (an out-of-table pair must not advance the scene).
  const bool fuse = !measure && in.capillary == nullptr;
  if (fuse && nt > 1 && (deferred_build_ != pairs_.rebuild_count || static_cast<int>(deferred_.size()) != nt))
    find_deferred(bounds);
  detail::ForceOutputs out{P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data()};
  const auto body = [&](int t) {
    const std::size_t lo = bounds[t], hi = bounds[t + 1];
    for (double* a : {out.fx, out.fy, out.fz, out.tx, out.ty, out.tz}) std::fill(a + lo, a + hi, 0.0);
    foreign_[t].clear();
    detail::FusedIntegration fi;
    if (fuse) {
      fi.integrate = integrate_range;
      fi.particles = &P;
      fi.pairs = &pairs_;
      fi.consts = &k;
      fi.kin = kin;
      if (nt > 1) {
        fi.deferred = deferred_[t].data();
        fi.ndeferred = deferred_[t].size();
      }
    }
    detail::accumulate_rows(law, measure, in, out, lo, hi, hi, foreign_[t], sums[t], fuse ? &fi : nullptr);
    if (nt > 1) {
#pragma omp barrier
      if (in.capillary != nullptr) {  // every thread sees the same flags after the barrier
        for (int u = 0; u < nt; ++u)
          if (sums[u].domain_error) return;
      }
      for (int u = 0; u < nt; ++u) {
        for (const detail::ForeignContribution& c : foreign_[u]) {
          if (c.j < lo || c.j >= hi) continue;
          out.fx[c.j] += c.f[0]; out.fy[c.j] += c.f[1]; out.fz[c.j] += c.f[2];
          out.tx[c.j] += c.f[3]; out.ty[c.j] += c.f[4]; out.tz[c.j] += c.f[5];
        }
      }
    }
    if (nt == 1 && sums[0].domain_error) return;
    if (!fi.done) {
      integrate_range(P, pairs_, k, lo, hi, measure, kin, max_u2[t], fsum[t]);
    } else {
      double u2 = fi.max_u2, unused = 0.0;
      for (std::size_t r = 0; r < fi.ndeferred; ++r) {
        double m = 0.0;
        integrate_range(P, pairs_, k, fi.deferred[r].first, fi.deferred[r].second, false, kin, m, unused);
        u2 = std::max(u2, m);
      }
      max_u2[t] = u2;
    }
  };
  if (nt == 1) {
    body(0);
  } else {
#pragma omp parallel num_threads(nt)
    body(omp_get_thread_num());
  }
  if (in.capillary != nullptr) {
    for (const detail::RowSums& r : sums) {  // fixed thread order: the first pair in row order
      if (!r.domain_error) continue;
#if PENDULAR_DEM_WET
      std::string why = wet::pair_domain_error(*in.capillary, P.radius[r.error_i], P.radius[r.error_j],
                                               P.id[r.error_i], P.id[r.error_j]);
      if (why.empty())  // at the table's boundary tolerance: still not a silent zero
        why = "capillary pair (particles " + std::to_string(P.id[r.error_i]) + ", " +
              std::to_string(P.id[r.error_j]) + ") failed the bridge table lookup";
      throw std::runtime_error(why);
#endif
    }
  }
  if (measure) {
    measure_ = StepMeasure{};
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const detail::RowSums& r : sums) {  // fixed thread order
      for (int c = 0; c < 9; ++c) m(c / 3, c % 3) += r.moment[c];
      measure_.affine_stiffness_n_m += Eigen::Vector3d(r.stiffness[0], r.stiffness[1], r.stiffness[2]);
      measure_.contacts += r.contacts;
      measure_.contact_force_sum_n += r.force_sum;
      measure_.elastic_energy_j += r.energy;
    }
    measure_.stress.add(ForceType::kContact, m);
    if (in.capillary != nullptr) {
      Eigen::Matrix3d mc = Eigen::Matrix3d::Zero();
      for (const detail::RowSums& r : sums) {
        for (int c = 0; c < 9; ++c) mc(c / 3, c % 3) += r.capillary_moment[c];
        measure_.menisci += r.menisci;
      }
      measure_.stress.add(ForceType::kCapillary, mc);
    }
  }
  double u2 = 0.0, f_total = 0.0;
  for (int t = 0; t < nt; ++t) {
    u2 = std::max(u2, max_u2[t]);
    f_total += fsum[t];
  }
  if (measure) measure_.net_force_sum_n = f_total;
  cell_.advance(dt_);
  time_ += dt_;
  ++steps_;
  if (pairs_.needs_rebuild(u2, cell_, settings_.neighbor)) rebuild_neighbors();
}

}  // namespace pendular::dem
