#include "spec_packing.h"

#include <zlib.h>

#include <stdexcept>

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {

std::string mib(std::int64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g MiB", static_cast<double>(bytes) / (1 << 20));
  return b;
}

double density_of(const v1::ExperimentSpec& s) {
  const double d = s.scene().material().density_kg_m3();
  return d > 0 ? d : 2650.0;
}

}  // namespace

std::string packing_name(const v1::ScenePacking& p) { return p.name().empty() ? "packing" : p.name(); }

std::optional<SpecError> check_scene_packing(const v1::ExperimentSpec& s, const ExperimentLimits& limits) {
  if (!s.scene().has_packing()) return std::nullopt;
  const v1::ScenePacking& p = s.scene().packing();
  const auto bytes = static_cast<std::int64_t>(p.content().size());
  if (bytes > limits.max_packing_bytes)
    return SpecError{true, "scene.packing.content", "<= " + std::to_string(limits.max_packing_bytes) + " bytes",
                     std::to_string(bytes) + " bytes",
                     "scene.packing.content of " + std::to_string(bytes) + " bytes (" + mib(bytes) +
                         ") exceeds this daemon's limit of " + mib(limits.max_packing_bytes) +
                         " (pendulard --max-packing-mb)"};
  if (p.content().empty())
    return SpecError{false, "scene.packing.content", "the text of an xyzr or LAMMPS data file", "empty",
                     "scene.packing.content must be the text of an xyzr or LAMMPS data file, got an empty one"};
  std::shared_ptr<const dem::Packing> pk;
  try {
    pk = scene_packing(s);
  } catch (const std::exception& e) {
    return SpecError{false, "scene.packing", "an xyzr or LAMMPS data file (atom_style sphere)", e.what(),
                     std::string("scene.packing: ") + e.what()};
  }
  const auto n = static_cast<long long>(pk->particles.size());
  if (n > limits.max_particles)
    return SpecError{true, "scene.packing", "<= " + std::to_string(limits.max_particles) + " particles",
                     std::to_string(n) + " particles",
                     "scene.packing " + packing_name(p) + " holds " + std::to_string(n) +
                         " particles, over this daemon's limit of " + std::to_string(limits.max_particles) +
                         " (pendulard --max-particles)"};
  return std::nullopt;
}

std::shared_ptr<const dem::Packing> scene_packing(const v1::ExperimentSpec& s) {
  if (!s.scene().has_packing()) return nullptr;
  const v1::ScenePacking& p = s.scene().packing();
  return std::make_shared<const dem::Packing>(dem::parse_packing(p.content(), packing_name(p), density_of(s)));
}

void leave_out_packing_content(v1::ExperimentSpec* spec) {
  if (!spec->scene().has_packing()) return;
  v1::ScenePacking* p = spec->mutable_scene()->mutable_packing();
  if (p->content().empty()) return;
  const std::string& c = p->content();
  p->set_content_bytes(static_cast<std::int64_t>(c.size()));
  p->set_content_crc32(static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(c.data()), static_cast<uInt>(c.size()))));
  p->clear_content();
}

}  // namespace pendular::server
