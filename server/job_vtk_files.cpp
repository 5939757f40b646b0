#include "job_vtk_files.h"

#include <spdlog/spdlog.h>
#include <zlib.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "experiments/vtk_recorder.h"
#include "io/vtk_xml.h"
#include "run_convert.h"
#include "vtk_output.h"

namespace pendular::server {

namespace v1 = pendular::v1;
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "manifest.pb";

std::uint32_t crc_of(const std::string& s) {
  return static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}

// A name the manifest may hold: one plain file name of this directory.
bool plain_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos && n.find('\0') == std::string::npos;
}

}  // namespace

std::string job_vtk_dir(const std::string& data_dir, const std::string& job_id) {
  return (fs::path(data_dir) / "vtk" / job_id).string();
}

void keep_vtk_files(const std::string& dir, const std::string& job_id, const std::vector<std::string>& files) {
  v1::VtkManifest m;
  m.set_job_id(job_id);
  for (auto& f : digest_files(dir, files)) *m.add_files() = std::move(f);
  v1::VtkManifestFile file;
  std::string payload = m.SerializeAsString();
  file.set_size(static_cast<std::int64_t>(payload.size()));
  file.set_crc32(crc_of(payload));
  file.set_payload(std::move(payload));
  write_file_atomically((fs::path(dir) / kManifest).string(), file.SerializeAsString());
}

v1::VtkManifest read_vtk_manifest(const std::string& dir, const std::string& job_id) {
  const std::string path = (fs::path(dir) / kManifest).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw VtkFilesLost("the VTK manifest of job " + job_id + " is missing (" + path + ")");
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const std::exception& e) {
    throw VtkFilesLost("the VTK manifest of job " + job_id + " cannot be read: " + e.what());
  }
  v1::VtkManifestFile file;
  v1::VtkManifest m;
  if (!file.ParseFromString(bytes) || static_cast<std::int64_t>(file.payload().size()) != file.size() ||
      crc_of(file.payload()) != file.crc32() || !m.ParseFromString(file.payload()))
    throw VtkFilesLost("the VTK manifest of job " + job_id + " is damaged (" + path + ": size or CRC-32 mismatch)");
  if (m.job_id() != job_id)
    throw VtkFilesLost("the VTK manifest in " + path + " belongs to job " + m.job_id() + ", not " + job_id);
  for (const auto& f : m.files())
    if (!plain_name(f.name()) || f.name() == kManifest)
      throw VtkFilesLost("the VTK manifest of job " + job_id + " is damaged (" + path + " lists a bad file name)");
  return m;
}

std::string checked_vtk_file(const std::string& dir, const v1::VtkFile& f) {
  const std::string path = (fs::path(dir) / f.name()).string();
  std::vector<v1::VtkFile> got;
  try {
    got = digest_files(dir, {f.name()});
  } catch (const std::exception&) {
    throw VtkFilesLost("VTK file " + f.name() + " is missing or unreadable (" + path + ")");
  }
  if (got[0].size() != f.size())
    throw VtkFilesLost("VTK file " + f.name() + " is damaged: " + std::to_string(got[0].size()) +
                       " bytes, the manifest says " + std::to_string(f.size()) + " (" + path + ")");
  if (got[0].crc32() != f.crc32())
    throw VtkFilesLost("VTK file " + f.name() + " is damaged: CRC-32 " + std::to_string(got[0].crc32()) +
                       ", the manifest says " + std::to_string(f.crc32()) + " (" + path + ")");
  return path;
}

std::string vtk_write_failure(const std::exception& e, const std::string& data_dir) {
  if (const auto* w = dynamic_cast<const io::WriteError*>(&e); w && w->error_number() == ENOSPC)
    return "disk full: " + data_dir + ": its VTK records could not be written (" + w->what() +
           "); submit it again when there is room, or with a larger outputs.vtk_interval";
  if (dynamic_cast<const experiments::VtkLimitReached*>(&e))
    return std::string(e.what()) + " (pendulard --max-vtk-records, --max-vtk-mb; or a larger outputs.vtk_interval)";
  return e.what();
}

void remove_vtk_files(const std::string& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec) spdlog::warn("cannot remove {}: {}", dir, ec.message());
}

}  // namespace pendular::server
