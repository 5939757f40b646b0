#include "vtk_fetch.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "pendular/v1/files.grpc.pb.h"

namespace pendular::client {

namespace v1 = pendular::v1;
namespace fs = std::filesystem;

VtkFetched fetch_vtk(const Connection& conn, const std::string& job_id, const std::string& dir) {
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw CliError(kUsage, "--vtk " + dir + " cannot be created" +
                                                               (ec ? ": " + ec.message() : std::string()));
  const fs::path partial = fs::path(dir) / (".vtk-partial-" + std::to_string(::getpid()));
  fs::remove_all(partial, ec);
  fs::create_directory(partial, ec);
  if (ec) throw CliError(kFailure, "cannot create " + partial.string() + ": " + ec.message());
  // A failed fetch leaves DIR as it was: without the partial files, and absent if it was.
  auto clean = [&] {
    std::error_code e2;
    fs::remove_all(partial, e2);
    if (!existed) fs::remove(dir, e2);  // only if empty
  };
  auto fail = [&](int code, const std::string& why) {
    clean();
    throw CliError(code, why);
  };
  auto stub = v1::ResultFilesService::NewStub(conn.channel);
  // Every file streams under one deadline: give long series room.
  auto c = conn.context();
  c->set_deadline(std::chrono::system_clock::now() +
                  std::chrono::seconds(static_cast<long long>(std::max(3600.0, conn.timeout_s))));
  v1::GetVtkFilesRequest req;
  req.set_id(job_id);
  auto reader = stub->GetVtkFiles(c.get(), req);
  v1::VtkFileChunk chunk;
  std::vector<v1::VtkFile> manifest;
  bool have_manifest = false;
  int current = -1, done = 0;
  std::ofstream out;
  uLong crc = 0;
  std::int64_t got = 0, bytes = 0;
  std::string damaged;
  while (damaged.empty() && reader->Read(&chunk)) {
    if (!have_manifest) {
      manifest.assign(chunk.manifest().begin(), chunk.manifest().end());
      for (const auto& f : manifest)
        if (f.name().empty() || f.name().find('/') != std::string::npos || f.name() == "." || f.name() == "..")
          damaged = "the daemon's manifest names a file outside the directory: '" + f.name() + "'";
      have_manifest = true;
      continue;
    }
    const int i = chunk.file_index();
    if (i < 0 || i >= static_cast<int>(manifest.size()) || (i != current && i != done)) {
      damaged = "the stream sent a chunk of file " + std::to_string(i) + " out of order";
      break;
    }
    const v1::VtkFile& f = manifest[static_cast<std::size_t>(i)];
    if (i != current) {
      current = i;
      out.open(partial / f.name(), std::ios::binary | std::ios::trunc);
      if (!out) fail(kFailure, "cannot write " + (partial / f.name()).string());
      crc = crc32(0L, Z_NULL, 0);
      got = 0;
    }
    if (chunk.offset() != got) {
      damaged = "VTK file " + f.name() + " arrived out of order";
      break;
    }
    const std::string& d = chunk.data();
    out.write(d.data(), static_cast<std::streamsize>(d.size()));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(d.data()), static_cast<uInt>(d.size()));
    got += static_cast<std::int64_t>(d.size());
    if (chunk.last()) {
      out.close();
      if (!out) fail(kFailure, "cannot write " + (partial / f.name()).string() + " (disk full?)");
      if (got != f.size() || static_cast<std::uint32_t>(crc) != f.crc32())
        damaged = "VTK file " + f.name() + " arrived damaged (" + std::to_string(got) + " of " +
                  std::to_string(f.size()) + " bytes, CRC-32 " + std::to_string(static_cast<std::uint32_t>(crc)) +
                  ", the manifest says " + std::to_string(f.crc32()) + ")";
      bytes += got;
      ++done;
    }
  }
  if (!damaged.empty()) {
    c->TryCancel();
    reader->Finish();
    fail(kFailure, damaged + "; nothing written to " + dir);
  }
  const grpc::Status st = reader->Finish();
  if (!st.ok()) {
    clean();
    check(st, conn);
  }
  if (!have_manifest || done != static_cast<int>(manifest.size()))
    fail(kFailure, "the VTK stream of job " + job_id + " ended early (" + std::to_string(done) + " of " +
                       std::to_string(manifest.size()) + " files); nothing written to " + dir);
  for (const auto& f : manifest) {
    fs::rename(partial / f.name(), fs::path(dir) / f.name(), ec);
    if (ec) fail(kFailure, "cannot move " + f.name() + " into " + dir + ": " + ec.message());
  }
  fs::remove_all(partial, ec);
  return VtkFetched{dir, done, bytes};
}

}  // namespace pendular::client
