#include "dem/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <omp.h>

#include "dem/contact_law.h"
#include "dem/force_kernel.h"

namespace pendular::dem {

Scene::Scene(Particles particles, PeriodicCell cell, SceneSettings settings)
    : particles_(std::move(particles)), cell_(std::move(cell)), settings_(settings) {
  if (particles_.size() == 0) throw std::invalid_argument("scene needs at least one particle");
  settings_.threads = std::max(1, settings_.threads);
  if (settings_.neighbor.skin_m <= 0.0) {
    const double rmin = *std::min_element(particles_.radius.begin(), particles_.radius.end());
    settings_.neighbor.skin_m = 0.4 * rmin;
  }
  dt_ = settings_.timestep_s > 0.0 ? settings_.timestep_s : settings_.timestep_safety * critical_timestep_s();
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

void Scene::rebuild_neighbors() { pairs_.rebuild(particles_, cell_, settings_.neighbor, settings_.threads); }

std::size_t Scene::index_of(std::uint32_t id) const {
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.id[i] == id) return i;
  }
  throw std::out_of_range("no particle with this id");
}

void Scene::step(bool measure) {
  compute_forces(measure);  // the law is dispatched once per step, inside
  integrate(measure);
}

void Scene::run(std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) step(false);
}

void Scene::compute_forces(bool measure) {
  Particles& P = particles_;
  const std::size_t n = P.size();
  const int nt = settings_.threads;
  detail::ForceInputs in;
  in.x = P.x.data(); in.y = P.y.data(); in.z = P.z.data();
  in.vx = P.vx.data(); in.vy = P.vy.data(); in.vz = P.vz.data();
  in.wx = P.wx.data(); in.wy = P.wy.data(); in.wz = P.wz.data();
  in.radius = P.radius.data(); in.inv_mass = P.inv_mass.data();
  in.first = pairs_.first.data();
  in.packed = pairs_.packed.data();
  in.state = pairs_.state.data();
  const Eigen::Matrix3d& h = cell_.h();
  for (std::uint32_t c = 0; c < 27; ++c) {
    const auto s = image_shift(c);
    const Eigen::Vector3d v = h * Eigen::Vector3d(s[0], s[1], s[2]);
    in.shift[c] = {v[0], v[1], v[2]};
  }
  const Eigen::Matrix3d& lg = cell_.velocity_gradient();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.l[3 * r + c] = lg(r, c);
  in.params = settings_.params;
  in.dt_s = dt_;
  const detail::KernelLaw law = settings_.law == LawKind::kPaper ? detail::KernelLaw::kPaper : detail::KernelLaw::kPeer;

  if (static_cast<int>(thread_buffers_.size()) != nt - 1) thread_buffers_.assign(nt - 1, {});
  for (auto& b : thread_buffers_) b.resize(6 * n);
  std::vector<detail::RowSums> sums(nt);
  const std::size_t np = pairs_.pairs.size();

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    detail::ForceOutputs out;
    if (t == 0) {
      out = {P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data()};
    } else {
      double* b = thread_buffers_[t - 1].data();
      out = {b, b + n, b + 2 * n, b + 3 * n, b + 4 * n, b + 5 * n};
    }
    for (double* a : {out.fx, out.fy, out.fz, out.tx, out.ty, out.tz}) std::fill(a, a + n, 0.0);
    // Rows split so that each thread gets about np / nt pairs.
    const std::uint32_t* first = in.first;
    const std::size_t ilo = static_cast<std::size_t>(
        std::lower_bound(first, first + n, static_cast<std::uint32_t>(np * t / nt)) - first);
    const std::size_t ihi = t == nt - 1 ? n
                                        : static_cast<std::size_t>(std::lower_bound(first, first + n,
                                                                                    static_cast<std::uint32_t>(np * (t + 1) / nt)) -
                                                                   first);
    detail::accumulate_rows(law, measure, in, out, ilo, ihi, sums[t]);
#pragma omp barrier
    if (nt > 1) {
      // Fixed-order reduction of the thread buffers into the particle arrays.
      const std::size_t plo = n * t / nt, phi = n * (t + 1) / nt;
      double* dst[6] = {P.fx.data(), P.fy.data(), P.fz.data(), P.tx.data(), P.ty.data(), P.tz.data()};
      for (int b = 0; b < nt - 1; ++b) {
        const double* src = thread_buffers_[b].data();
        for (int c = 0; c < 6; ++c) {
          double* o = dst[c];
          const double* s = src + c * n;
#pragma omp simd
          for (std::size_t k = plo; k < phi; ++k) o[k] += s[k];
        }
      }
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
  }
}

void Scene::integrate(bool measure) {
  Particles& P = particles_;
  const std::size_t n = P.size();
  const int nt = settings_.threads;
  const double dt = dt_, alpha = settings_.local_damping;
  const Eigen::Matrix3d& lg = cell_.velocity_gradient();
  const double l00 = lg(0, 0), l01 = lg(0, 1), l02 = lg(0, 2), l10 = lg(1, 0), l11 = lg(1, 1), l12 = lg(1, 2),
               l20 = lg(2, 0), l21 = lg(2, 1), l22 = lg(2, 2);
  // Affine map from the list build to the end of this step, for the displacement test.
  const Eigen::Matrix3d mn = (Eigen::Matrix3d::Identity() + lg * dt) * pairs_.deformation_since_build(cell_);
  const double m00 = mn(0, 0), m01 = mn(0, 1), m02 = mn(0, 2), m10 = mn(1, 0), m11 = mn(1, 1), m12 = mn(1, 2),
               m20 = mn(2, 0), m21 = mn(2, 1), m22 = mn(2, 2);
  double* x = P.x.data(); double* y = P.y.data(); double* z = P.z.data();
  double* vx = P.vx.data(); double* vy = P.vy.data(); double* vz = P.vz.data();
  double* wx = P.wx.data(); double* wy = P.wy.data(); double* wz = P.wz.data();
  const double *fx = P.fx.data(), *fy = P.fy.data(), *fz = P.fz.data();
  const double *tx = P.tx.data(), *ty = P.ty.data(), *tz = P.tz.data();
  const double *im = P.inv_mass.data(), *ii = P.inv_inertia.data();
  const double *rx = pairs_.ref_x.data(), *ry = pairs_.ref_y.data(), *rz = pairs_.ref_z.data();
  std::vector<double> max_u2(nt, 0.0), fsum(nt, 0.0);

  // Cundall: each component of the force is reduced by alpha|f| when it does work, increased when
  // it resists motion (sign of f times the mid-step velocity estimate). Written branch-free
  // (sign as a difference of comparisons) so the loop vectorises.
  const auto damp = [alpha](double f, double v, double a_half) {
    const double s = f * (v + a_half);
    const double sgn = static_cast<double>(s > 0.0) - static_cast<double>(s < 0.0);
    return f * (1.0 - alpha * sgn);
  };
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    double mu2 = 0.0, fs = 0.0;
    if (measure) {
      for (std::size_t i = lo; i < hi; ++i) fs += std::sqrt(fx[i] * fx[i] + fy[i] * fy[i] + fz[i] * fz[i]);
    }
#pragma omp simd reduction(max : mu2)
    for (std::size_t i = lo; i < hi; ++i) {
      const double hm = 0.5 * dt * im[i], hi2 = 0.5 * dt * ii[i];
      const double nvx = vx[i] + dt * im[i] * damp(fx[i], vx[i], hm * fx[i]);
      const double nvy = vy[i] + dt * im[i] * damp(fy[i], vy[i], hm * fy[i]);
      const double nvz = vz[i] + dt * im[i] * damp(fz[i], vz[i], hm * fz[i]);
      vx[i] = nvx;
      vy[i] = nvy;
      vz[i] = nvz;
      wx[i] += dt * ii[i] * damp(tx[i], wx[i], hi2 * tx[i]);
      wy[i] += dt * ii[i] * damp(ty[i], wy[i], hi2 * ty[i]);
      wz[i] += dt * ii[i] * damp(tz[i], wz[i], hi2 * tz[i]);
      const double xi = x[i], yi = y[i], zi = z[i];
      const double nx = xi + dt * (nvx + l00 * xi + l01 * yi + l02 * zi);
      const double ny = yi + dt * (nvy + l10 * xi + l11 * yi + l12 * zi);
      const double nz = zi + dt * (nvz + l20 * xi + l21 * yi + l22 * zi);
      x[i] = nx;
      y[i] = ny;
      z[i] = nz;
      const double ux = nx - (m00 * rx[i] + m01 * ry[i] + m02 * rz[i]);
      const double uy = ny - (m10 * rx[i] + m11 * ry[i] + m12 * rz[i]);
      const double uz = nz - (m20 * rx[i] + m21 * ry[i] + m22 * rz[i]);
      mu2 = std::max(mu2, ux * ux + uy * uy + uz * uz);
    }
    max_u2[t] = mu2;
    fsum[t] = fs;
  }
  double u2 = 0.0, f_total = 0.0;
  for (int t = 0; t < nt; ++t) {
    u2 = std::max(u2, max_u2[t]);
    f_total += fsum[t];
  }
  if (measure) measure_.net_force_sum_n = f_total;
  cell_.advance(dt);
  time_ += dt;
  ++steps_;
  if (pairs_.needs_rebuild(u2, cell_, settings_.neighbor)) rebuild_neighbors();
}

}  // namespace pendular::dem
