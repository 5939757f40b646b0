#include "dem/loose_cloud.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace pendular::dem {

Packing make_loose_cloud(const CloudSpec& spec, const ParticleSizeDistribution& psd) {
  if (spec.particles == 0) throw std::invalid_argument("cloud needs particles");
  if (!(spec.solid_fraction > 0.0 && spec.solid_fraction < 0.45)) {
    throw std::invalid_argument("cloud solid fraction must be in (0, 0.45)");
  }
  std::mt19937_64 rng(spec.seed);
  std::vector<double> d = psd.sample_diameters_m(spec.particles, rng);
  // Large spheres first: they are the hard ones to fit.
  std::sort(d.begin(), d.end(), std::greater<>());
  double vs = 0.0;
  for (double di : d) vs += std::numbers::pi / 6.0 * di * di * di;
  const double len = std::cbrt(vs / spec.solid_fraction);
  const double rmax = 0.5 * d.front();

  // Hash grid of placed spheres; bin width >= largest diameter so 27 bins cover every overlap.
  const int nb = std::max(1, static_cast<int>(len / (2.0 * rmax)));
  const double bw = len / nb;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nb) * nb * nb);
  Packing out{PeriodicCell::box(len, len, len), {}, {}, false, std::nullopt};
  Particles& p = out.particles;
  const auto wrapd = [len](double a) { return a - len * std::round(a / len); };
  for (double di : d) {
    const double r = 0.5 * di;
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double cx = uniform01(rng) * len, cy = uniform01(rng) * len, cz = uniform01(rng) * len;
      const int bx = std::min(nb - 1, static_cast<int>(cx / bw)), by = std::min(nb - 1, static_cast<int>(cy / bw)),
                bz = std::min(nb - 1, static_cast<int>(cz / bw));
      bool ok = true;
      for (int oz = -1; oz <= 1 && ok; ++oz) {
        for (int oy = -1; oy <= 1 && ok; ++oy) {
          for (int ox = -1; ox <= 1 && ok; ++ox) {
            const int gx = (bx + ox + nb) % nb, gy = (by + oy + nb) % nb, gz = (bz + oz + nb) % nb;
            for (std::uint32_t k : grid[(static_cast<std::size_t>(gz) * nb + gy) * nb + gx]) {
              const double dx = wrapd(p.x[k] - cx), dy = wrapd(p.y[k] - cy), dz = wrapd(p.z[k] - cz);
              const double rs = p.radius[k] + r;
              if (dx * dx + dy * dy + dz * dz < rs * rs) {
                ok = false;
                break;
              }
            }
          }
        }
      }
      if (!ok) continue;
      grid[(static_cast<std::size_t>(bz) * nb + by) * nb + bx].push_back(static_cast<std::uint32_t>(p.size()));
      p.add(cx, cy, cz, r, spec.density_kg_m3);
      placed = true;
    }
    if (!placed) throw std::runtime_error("loose cloud: could not place a sphere; lower the solid fraction");
  }
  return out;
}

}  // namespace pendular::dem
