#include "dem/packing_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pendular::dem {

Packing load_packing(const std::string& path, double density_kg_m3) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open packing " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  std::istringstream head(line);
  std::string hash, word;
  double lx = 0, ly = 0, lz = 0;
  if (!(head >> hash >> word >> lx >> ly >> lz) || hash != "#" || word != "cell" || lx <= 0 || ly <= 0 ||
      lz <= 0) {
    throw std::runtime_error(path + ":1: expected '# cell Lx Ly Lz' with positive lengths");
  }
  Packing p{PeriodicCell::box(lx, ly, lz), {}};
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double x, y, z, r;
    if (!(row >> x >> y >> z >> r) || !(r > 0.0)) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'x y z r' with r > 0");
    }
    p.particles.add(x, y, z, r, density_kg_m3);
  }
  if (p.particles.size() == 0) throw std::runtime_error(path + ": no particles");
  return p;
}

void save_packing(const std::string& path, const PeriodicCell& cell, const Particles& particles) {
  const Eigen::Matrix3d& h = cell.h();
  if (std::abs(h(0, 1)) + std::abs(h(0, 2)) + std::abs(h(1, 0)) + std::abs(h(1, 2)) + std::abs(h(2, 0)) +
          std::abs(h(2, 1)) > 1e-12 * h.diagonal().sum()) {
    throw std::runtime_error("save_packing: only orthorhombic cells fit the xyzr format");
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write packing " + path);
  std::fprintf(f, "# cell %.10e %.10e %.10e\n", h(0, 0), h(1, 1), h(2, 2));
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double l[3] = {h(0, 0), h(1, 1), h(2, 2)};
    double c[3] = {particles.x[i], particles.y[i], particles.z[i]};
    for (int k = 0; k < 3; ++k) c[k] -= l[k] * std::floor(c[k] / l[k]);
    std::fprintf(f, "%.10e %.10e %.10e %.10e\n", c[0], c[1], c[2], particles.radius[i]);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("error writing packing " + path);
}

}  // namespace pendular::dem
