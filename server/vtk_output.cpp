#include "vtk_output.h"

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "experiments/validate.h"
#include "format.h"

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {
constexpr const char* kField = "outputs.vtk_interval";

SpecError invalid_interval(const std::string& range, double got, const std::string& why = "") {
  const std::string g = format_number(got);
  return SpecError{false, kField, range, g,
                   std::string(kField) + " must be " + range + ", got " + g + (why.empty() ? "" : " (" + why + ")")};
}
}  // namespace

bool wants_vtk(const v1::ExperimentSpec& s) { return s.outputs().vtk_interval() > 0; }

long long triaxial_vtk_records(const v1::ExperimentSpec& s) {
  const double v = s.outputs().vtk_interval();
  if (!(v > 0)) return 0;
  const double n = std::floor(s.triaxial().max_axial_strain() / v);
  return n > 1e15 ? static_cast<long long>(1e15) : static_cast<long long>(n) + 3;
}

std::optional<SpecError> check_vtk_output(const v1::ExperimentSpec& s, const ExperimentLimits& limits) {
  const double v = s.outputs().vtk_interval();
  if (v == 0) return std::nullopt;
  const bool triaxial = s.has_triaxial();
  if (!std::isfinite(v) || v < 0)
    return invalid_interval(triaxial ? "0 (no VTK) or an axial strain in (0, 0.5]"
                                     : "0 (no VTK) or a whole number of steps >= 1",
                            v);
  if (!triaxial && v != std::floor(v))
    return invalid_interval("0 (no VTK) or a whole number of steps >= 1", v,
                            kind_of(s) + " records every that many steps while its servo works");
  const experiments::VtkOutput out = vtk_output_of(s, "vtk", 0, 0);
  if (auto e = experiments::check(out)) {
    experiments::FieldError r = experiments::renamed(*e, kField);
    return SpecError{false, r.field, r.range, r.got, r.message};
  }
  if (triaxial) {
    const long long records = triaxial_vtk_records(s);
    if (records > limits.max_vtk_records)
      return SpecError{true, kField, "<= " + std::to_string(limits.max_vtk_records) + " records",
                       std::to_string(records) + " records",
                       std::string(kField) + " " + format_number(v) + " asks for " + std::to_string(records) +
                           " VTK records up to triaxial.max_axial_strain " +
                           format_number(s.triaxial().max_axial_strain()) + ", over this daemon's limit of " +
                           std::to_string(limits.max_vtk_records) + " per job (pendulard --max-vtk-records)"};
  }
  return std::nullopt;
}

experiments::VtkOutput vtk_output_of(const v1::ExperimentSpec& s, const std::string& dir, std::size_t max_records,
                                     std::uint64_t max_bytes) {
  experiments::VtkOutput out;
  out.dir = dir;
  const double v = s.outputs().vtk_interval();
  if (s.has_triaxial()) {
    out.every_strain = v;
  } else {
    out.every_steps = v >= 1e18 ? static_cast<std::int64_t>(1e18) : static_cast<std::int64_t>(v);
  }
  out.max_records = max_records;
  out.max_bytes = max_bytes;
  return out;
}

std::vector<v1::VtkFile> digest_files(const std::string& dir, const std::vector<std::string>& files) {
  std::vector<v1::VtkFile> out;
  out.reserve(files.size());
  std::vector<char> buf(1 << 20);
  for (const auto& name : files) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path);
    uLong crc = crc32(0L, Z_NULL, 0);
    std::int64_t size = 0;
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const auto n = static_cast<std::size_t>(in.gcount());
      if (n == 0) break;
      crc = crc32(crc, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(n));
      size += static_cast<std::int64_t>(n);
    }
    if (in.bad()) throw std::runtime_error("cannot read " + path);
    v1::VtkFile f;
    f.set_name(name);
    f.set_size(size);
    f.set_crc32(static_cast<std::uint32_t>(crc));
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace pendular::server
