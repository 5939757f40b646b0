#include "result_files_service.h"

#include <zlib.h>

#include <fstream>
#include <vector>

#include "job_vtk_files.h"
#include "pendular/v1/experiments.pb.h"
#include "store_status.h"
#include "vtk_output.h"

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {
constexpr std::size_t kChunkBytes = 1 << 20;
constexpr std::size_t kMaxIdBytes = 64;  // as ExperimentService's
}  // namespace

grpc::Status ResultFilesServiceImpl::GetVtkFiles(grpc::ServerContext* ctx, const v1::GetVtkFilesRequest* req,
                                                 grpc::ServerWriter<v1::VtkFileChunk>* writer) {
  return guarded("GetVtkFiles", data_dir_, [&]() -> grpc::Status {
    try {
      return get_vtk_files(ctx, req, writer);
    } catch (const VtkFilesLost& e) {
      return {grpc::StatusCode::DATA_LOSS, e.what()};
    }
  });
}

grpc::Status ResultFilesServiceImpl::get_vtk_files(grpc::ServerContext* ctx, const v1::GetVtkFilesRequest* req,
                                                   grpc::ServerWriter<v1::VtkFileChunk>* writer) {
  if (req->id().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "id must not be empty"};
  if (req->id().size() > kMaxIdBytes)
    return {grpc::StatusCode::NOT_FOUND, "no job " + clip(req->id(), kMaxIdBytes) + " (ids are at most 64 bytes)"};
  auto j = store_.get_job(req->id());
  if (!j) return {grpc::StatusCode::NOT_FOUND, "no job " + req->id() + " (see `pendular jobs`)"};
  if (!caller_of(*ctx, tokens_.get()).may_access(j->owner))
    return {grpc::StatusCode::PERMISSION_DENIED, "job " + j->id + " belongs to another user"};
  v1::ExperimentSpec spec;
  if (!spec.ParseFromString(j->spec))
    throw StoreError("the spec of job " + j->id + " cannot be read", StoreFault::corrupt, j->id);
  if (!wants_vtk(spec))
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + j->id + " has no VTK records: its spec has no outputs.vtk_interval"};
  if (j->state != JobState::succeeded)
    return {grpc::StatusCode::FAILED_PRECONDITION,
            "job " + j->id + " is " + to_string(j->state) + "; its VTK records exist once it has succeeded"};
  const std::string dir = job_vtk_dir(data_dir_, j->id);
  const v1::VtkManifest m = read_vtk_manifest(dir, j->id);
  v1::VtkFileChunk head;
  std::int64_t total = 0;
  for (const auto& f : m.files()) {
    *head.add_manifest() = f;
    total += f.size();
  }
  head.set_total_bytes(total);
  head.set_file_index(-1);  // the manifest alone
  if (!writer->Write(head)) return {grpc::StatusCode::CANCELLED, "the caller went away"};
  std::vector<char> buf(kChunkBytes);
  for (int i = 0; i < m.files_size(); ++i) {
    const v1::VtkFile& f = m.files(i);
    const std::string path = checked_vtk_file(dir, f);  // whole file checked before any of it is sent
    std::ifstream in(path, std::ios::binary);
    if (!in) throw VtkFilesLost("VTK file " + f.name() + " is missing or unreadable (" + path + ")");
    uLong crc = crc32(0L, Z_NULL, 0);
    std::int64_t offset = 0;
    bool last = false;
    while (!last) {
      if (ctx->IsCancelled()) return {grpc::StatusCode::CANCELLED, "the caller went away"};
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const auto n = static_cast<std::size_t>(in.gcount());
      if (in.bad()) throw VtkFilesLost("VTK file " + f.name() + " cannot be read (" + path + ")");
      crc = crc32(crc, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(n));
      last = offset + static_cast<std::int64_t>(n) >= f.size() || n == 0;
      if (last && (offset + static_cast<std::int64_t>(n) != f.size() || static_cast<std::uint32_t>(crc) != f.crc32()))
        throw VtkFilesLost("VTK file " + f.name() + " changed while it was sent (" + path + ")");
      v1::VtkFileChunk c;
      c.set_file_index(i);
      c.set_offset(offset);
      c.set_data(buf.data(), n);
      c.set_last(last);
      if (!writer->Write(c)) return {grpc::StatusCode::CANCELLED, "the caller went away"};
      offset += static_cast<std::int64_t>(n);
    }
  }
  return grpc::Status::OK;
}

}  // namespace pendular::server
