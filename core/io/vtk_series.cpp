#include "io/vtk_series.h"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace pendular::io {
namespace {

const char* const kKinds[] = {"particles", "contacts", "menisci", "cell"};

std::string fmt(const char* f, double v) {
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

std::string record_file_name(const std::string& kind, std::size_t index) {
  char b[32];
  std::snprintf(b, sizeof b, "_%04zu.vtu", index);
  return kind + b;
}

VtkSeries::VtkSeries(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw WriteError("vtk: empty output directory", EINVAL);
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw WriteError("vtk: cannot create directory " + dir_ + (ec ? ": " + ec.message() : ""),
                     ec ? ec.value() : ENOTDIR);
}

RecordSummary VtkSeries::write(const dem::Scene& scene, const FrameInfo& info) {
  const FramePieces f = frame_pieces(scene, info);
  const std::size_t index = entries_.size();
  const std::filesystem::path d(dir_);
  const UnstructuredPiece* pieces[] = {&f.particles, &f.contacts, &f.menisci, &f.cell};
  std::uint64_t bytes = 0;
  for (int k = 0; k < 4; ++k) {
    const std::string text = unstructured_grid_xml(*pieces[k]);
    write_file_atomically((d / record_file_name(kKinds[k], index)).string(), text);
    bytes += text.size();
  }
  entries_.push_back(info);
  record_bytes_ += bytes;
  last_record_bytes_ = bytes;
  pvd_bytes_ = 0;
  for (const char* kind : kKinds) {
    std::vector<PvdEntry> list;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const FrameInfo& e = entries_[i];
      list.push_back({e.time_s,
                      record_file_name(kind, i),
                      {{"step", std::to_string(e.step)},
                       {"strain", fmt("%.10g", e.strain)},
                       {"suction_pa", fmt("%.10g", e.suction_pa)},
                       {"phase", e.phase}}});
    }
    const std::string text = pvd_xml(list);
    write_file_atomically((d / (std::string(kind) + ".pvd")).string(), text);
    pvd_bytes_ += text.size();
  }
  RecordSummary s;
  s.index = index;
  s.particles = scene.particles().size();
  s.contacts = f.contacts_count;
  s.menisci = f.menisci_count;
  s.liquid_volume_m3 = f.liquid_volume_m3;
  s.bytes = bytes;
  return s;
}

std::vector<std::string> VtkSeries::files() const {
  std::vector<std::string> out;
  out.reserve(4 * entries_.size() + 4);
  for (std::size_t i = 0; i < entries_.size(); ++i)
    for (const char* kind : kKinds) out.push_back(record_file_name(kind, i));
  if (!entries_.empty())
    for (const char* kind : kKinds) out.push_back(std::string(kind) + ".pvd");
  return out;
}

}  // namespace pendular::io
