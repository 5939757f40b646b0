#include "dem/packing_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pendular::dem {
namespace {

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw std::runtime_error(name + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Lines of the text, without the trailing '\r' of files written on Windows.
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    out.push_back(l);
    if (end == text.size()) break;
    start = end + 1;
  }
  return out;
}

std::string_view strip_comment(std::string_view l) {
  const auto h = l.find('#');
  return h == std::string_view::npos ? l : l.substr(0, h);
}

bool blank(std::string_view l) { return l.find_first_not_of(" \t") == std::string_view::npos; }

Packing parse_xyzr(const std::vector<std::string_view>& lines, const std::string& name, double density) {
  std::istringstream head{std::string(lines[0])};
  std::string hash, word;
  double lx = 0, ly = 0, lz = 0;
  if (!(head >> hash >> word >> lx >> ly >> lz) || hash != "#" || word != "cell" || !(lx > 0) || !(ly > 0) ||
      !(lz > 0) || !std::isfinite(lx + ly + lz))
    fail(name, 1, "expected '# cell Lx Ly Lz' with positive lengths in m");
  Packing p{PeriodicCell::box(lx, ly, lz), {}, {}, false, std::nullopt};
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::string_view l = lines[k];
    if (blank(l) || l.find_first_not_of(" \t") == l.find('#')) continue;
    std::istringstream row{std::string(l)};
    double x, y, z, r;
    std::string extra;
    if (!(row >> x >> y >> z >> r) || (row >> extra) || !std::isfinite(x + y + z + r) || !(r > 0.0))
      fail(name, static_cast<int>(k + 1), "expected 'x y z r' (m) with finite values and r > 0");
    p.particles.add(x, y, z, r, density);
    p.source.push_back(static_cast<std::int64_t>(k + 1));
  }
  if (p.particles.size() == 0) fail(name, 0, "no particles");
  return p;
}

// The LAMMPS section keywords a data file may hold; rows of other sections are skipped.
bool is_section(std::string_view l) {
  static const char* kSections[] = {"Atoms", "Velocities", "Masses", "Ellipsoids", "Lines", "Triangles", "Bodies",
                                    "Bonds", "Angles", "Dihedrals", "Impropers", "Pair Coeffs", "PairIJ Coeffs",
                                    "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs", "Improper Coeffs"};
  const std::string_view s = strip_comment(l);
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string_view::npos) return false;
  const auto b = s.find_last_not_of(" \t");
  const std::string_view w = s.substr(a, b - a + 1);
  for (const char* k : kSections)
    if (w == k) return true;
  return false;
}

Packing parse_lammps(const std::vector<std::string_view>& lines, const std::string& name, double density) {
  long long natoms = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool have[3] = {false, false, false};
  double xy = 0, xz = 0, yz = 0;
  std::size_t k = 1;  // the first line is the title
  for (; k < lines.size(); ++k) {
    const std::string_view l = strip_comment(lines[k]);
    if (blank(l)) continue;
    if (is_section(lines[k])) break;
    std::istringstream row{std::string(l)};
    double a = 0, b = 0, c = 0;
    std::string w1, w2, w3;
    const int line = static_cast<int>(k + 1);
    if (l.find("xlo") != std::string_view::npos || l.find("ylo") != std::string_view::npos ||
        l.find("zlo") != std::string_view::npos) {
      if (!(row >> a >> b >> w1 >> w2) || !std::isfinite(a + b) || !(b > a))
        fail(name, line, "expected 'lo hi xlo xhi' (or y, z) with lo < hi");
      const int axis = w1 == "xlo" ? 0 : w1 == "ylo" ? 1 : w1 == "zlo" ? 2 : -1;
      if (axis < 0) fail(name, line, "unknown box line");
      lo[axis] = a;
      hi[axis] = b;
      have[axis] = true;
    } else if (l.find("xy") != std::string_view::npos && l.find("xz") != std::string_view::npos) {
      if (!(row >> a >> b >> c) || !std::isfinite(a + b + c)) fail(name, line, "expected 'xy xz yz' tilt factors");
      xy = a;
      xz = b;
      yz = c;
    } else if (l.find("atoms") != std::string_view::npos) {
      long long n = 0;
      if (!(row >> n >> w1) || w1 != "atoms" || n <= 0) fail(name, line, "expected 'N atoms' with N > 0");
      natoms = n;
    }
    // Other header lines (atom types, bonds, extra/...) do not concern a sphere packing.
  }
  if (natoms < 0) fail(name, 0, "not a Pendular xyzr file (no '# cell' first line) nor a LAMMPS data file (no 'N atoms')");
  for (int a = 0; a < 3; ++a)
    if (!have[a]) fail(name, 0, std::string("LAMMPS data file without '") + "xyz"[a] + "lo " + "xyz"[a] + "hi'");
  Eigen::Matrix3d h;
  h << hi[0] - lo[0], xy, xz, 0, hi[1] - lo[1], yz, 0, 0, hi[2] - lo[2];

  // The Atoms section.
  for (; k < lines.size(); ++k)
    if (is_section(lines[k]) && strip_comment(lines[k]).find("Atoms") != std::string_view::npos) break;
  if (k == lines.size()) fail(name, 0, "LAMMPS data file without an Atoms section");
  const std::string_view head = lines[k];
  if (const auto hash = head.find('#'); hash != std::string_view::npos) {
    std::istringstream c{std::string(head.substr(hash + 1))};
    std::string style;
    if ((c >> style) && style != "sphere")
      fail(name, static_cast<int>(k + 1), "atom style '" + style + "': only atom_style sphere is read");
  }
  struct Atom {
    long long id;
    double x, y, z, r, rho;
    int line;
  };
  std::vector<Atom> atoms;
  atoms.reserve(static_cast<std::size_t>(std::min<long long>(natoms, 10000000)));
  for (++k; k < lines.size() && static_cast<long long>(atoms.size()) < natoms; ++k) {
    const std::string_view l = strip_comment(lines[k]);
    if (blank(l)) continue;
    const int line = static_cast<int>(k + 1);
    if (is_section(lines[k])) fail(name, line, "the Atoms section holds " + std::to_string(atoms.size()) + " of " +
                                                   std::to_string(natoms) + " atoms");
    std::istringstream row{std::string(l)};
    Atom a{};
    long long type = 0;
    double d = 0;
    if (!(row >> a.id >> type >> d >> a.rho >> a.x >> a.y >> a.z) || !std::isfinite(d + a.rho + a.x + a.y + a.z))
      fail(name, line, "expected 'id type diameter density x y z' (atom_style sphere, SI units)");
    if (!(d > 0)) fail(name, line, "atom " + std::to_string(a.id) + ": diameter " + num(d) + " m: must be > 0");
    if (!(a.rho > 0)) fail(name, line, "atom " + std::to_string(a.id) + ": density " + num(a.rho) + ": must be > 0");
    a.r = 0.5 * d;
    a.line = line;
    atoms.push_back(a);
  }
  if (static_cast<long long>(atoms.size()) < natoms)
    fail(name, 0, "the Atoms section holds " + std::to_string(atoms.size()) + " of " + std::to_string(natoms) + " atoms");
  std::sort(atoms.begin(), atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < atoms.size(); ++i)
    if (atoms[i].id == atoms[i - 1].id)
      fail(name, std::max(atoms[i].line, atoms[i - 1].line), "atom id " + std::to_string(atoms[i].id) + " twice");
  Packing p{PeriodicCell(h), {}, {}, true, atoms.front().rho};
  for (const Atom& a : atoms) {
    if (std::abs(a.rho - atoms.front().rho) > 1e-9 * atoms.front().rho)
      fail(name, a.line, "atom " + std::to_string(a.id) + " has density " + num(a.rho) + ", atom " +
                             std::to_string(atoms.front().id) + " " + num(atoms.front().rho) +
                             " kg/m^3: a scene has one material");
    p.particles.add(a.x - lo[0], a.y - lo[1], a.z - lo[2], a.r, density);
    p.source.push_back(a.id);
  }
  return p;
}

}  // namespace

std::string Packing::name_of(std::size_t i) const {
  if (i >= source.size()) return "particle " + std::to_string(i);
  return (lammps ? "atom " : "line ") + std::to_string(source[i]);
}

Packing parse_packing(std::string_view text, const std::string& name, double density_kg_m3) {
  const std::vector<std::string_view> lines = lines_of(text);
  if (lines.empty() || (lines.size() == 1 && blank(lines[0]))) fail(name, 0, "empty file");
  std::istringstream first{std::string(lines[0])};
  std::string a, b;
  first >> a >> b;
  if (a == "#" && b == "cell") return parse_xyzr(lines, name, density_kg_m3);
  if (a == "#cell") fail(name, 1, "expected '# cell Lx Ly Lz' (a space after '#')");
  return parse_lammps(lines, name, density_kg_m3);
}

Packing load_packing(const std::string& path, double density_kg_m3, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open packing " + path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error("cannot read packing " + path);
  if (static_cast<std::size_t>(size) > max_bytes)
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                             " a packing may have");
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), size)) throw std::runtime_error("cannot read packing " + path);
  return parse_packing(text, path, density_kg_m3);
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

std::optional<std::string> check_packing(const Packing& p, double max_overlap_fraction) {
  const Particles& P = p.particles;
  const std::size_t n = P.size();
  if (n == 0) return "no particles";
  const Eigen::Matrix3d& h = p.cell.h();
  if (!(std::isfinite(h.sum()) && p.cell.volume_m3() > 0)) return "the cell has no positive volume";
  const Eigen::Matrix3d& hinv = p.cell.h_inverse();
  std::vector<Eigen::Vector3d> s(n);
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = P.radius[i];
    if (!(std::isfinite(r) && r > 0)) return p.name_of(i) + ": radius " + num(r) + " m: must be finite and > 0";
    rmax = std::max(rmax, r);
    s[i] = hinv * Eigen::Vector3d(P.x[i], P.y[i], P.z[i]);
    for (int k = 0; k < 3; ++k)
      if (!(s[i][k] >= -1e-9 && s[i][k] <= 1 + 1e-9)) {
        const Eigen::Vector3d x(P.x[i], P.y[i], P.z[i]);
        return p.name_of(i) + ": centre (" + num(x.x()) + ", " + num(x.y()) + ", " + num(x.z()) +
               ") m lies outside the cell (reduced coordinate " + num(s[i][k]) + " along cell vector " +
               std::to_string(k + 1) + ", must be in [0, 1])";
      }
    for (int k = 0; k < 3; ++k) s[i][k] -= std::floor(s[i][k]);
  }
  // Bins of at least two largest radii in every perpendicular width: a pair that overlaps lies in
  // neighbouring bins (periodic).
  const Eigen::Vector3d widths = p.cell.perpendicular_widths_m();
  int nb[3];
  for (int k = 0; k < 3; ++k) nb[k] = std::max(1, std::min(1000, static_cast<int>(widths[k] / (2 * rmax))));
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nb[0]) * nb[1] * nb[2]);
  const auto bin_of = [&](const Eigen::Vector3d& si, int k) { return std::min(nb[k] - 1, static_cast<int>(si[k] * nb[k])); };
  for (std::size_t i = 0; i < n; ++i)
    bins[(static_cast<std::size_t>(bin_of(s[i], 2)) * nb[1] + bin_of(s[i], 1)) * nb[0] + bin_of(s[i], 0)].push_back(
        static_cast<std::uint32_t>(i));
  double worst = 0;
  std::size_t wi = 0, wj = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int b[3] = {bin_of(s[i], 0), bin_of(s[i], 1), bin_of(s[i], 2)};
    // Each neighbouring bin once, even where a dimension has fewer than 3 bins.
    std::vector<std::size_t> seen;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int gx = (b[0] + dx + nb[0]) % nb[0], gy = (b[1] + dy + nb[1]) % nb[1], gz = (b[2] + dz + nb[2]) % nb[2];
          const std::size_t g = (static_cast<std::size_t>(gz) * nb[1] + gy) * nb[0] + gx;
          if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
          seen.push_back(g);
          for (std::uint32_t j : bins[g]) {
            if (j <= i) continue;
            Eigen::Vector3d ds = s[j] - s[i];
            for (int k = 0; k < 3; ++k) ds[k] -= std::round(ds[k]);
            const double d = (h * ds).norm();
            const double ov = (P.radius[i] + P.radius[j] - d) / std::min(P.radius[i], P.radius[j]);
            if (ov > worst) {
              worst = ov;
              wi = i;
              wj = j;
            }
          }
        }
  }
  if (worst > max_overlap_fraction)
    return p.name_of(wi) + " and " + p.name_of(wj) + " overlap by " + num(worst) +
           " of the smaller radius (at most " + num(max_overlap_fraction) + ")";
  return std::nullopt;
}

double median_diameter_m(const Particles& p) {
  std::vector<std::pair<double, double>> dm;  // diameter, mass (proportional to r^3)
  double total = 0;
  for (double r : p.radius) {
    dm.emplace_back(2 * r, r * r * r);
    total += r * r * r;
  }
  if (dm.empty()) return 0;
  std::sort(dm.begin(), dm.end());
  double acc = 0;
  for (const auto& [d, m] : dm) {
    acc += m;
    if (acc >= 0.5 * total) return d;
  }
  return dm.back().first;
}

}  // namespace pendular::dem
