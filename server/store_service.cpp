#include "store_service.h"

#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "store_status.h"

namespace pendular::server {

namespace v1 = pendular::v1;

namespace {
constexpr std::size_t kChunkBytes = 1 << 20;
constexpr const char* kPrefix = "backup-";
constexpr const char* kSuffix = ".tmp";

void remove_snapshot(const std::string& path) {
  std::error_code ec;
  for (const char* ext : {"", "-journal", "-wal", "-shm"}) std::filesystem::remove(path + ext, ec);
}
}  // namespace

void StoreServiceImpl::remove_leftovers(const std::string& data_dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(data_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kPrefix, 0) == 0 && name.find(kSuffix) != std::string::npos) std::filesystem::remove(e.path(), ec);
  }
}

grpc::Status StoreServiceImpl::Backup(grpc::ServerContext* ctx, const v1::BackupRequest*,
                                      grpc::ServerWriter<v1::BackupChunk>* writer) {
  if (const Caller who = caller_of(*ctx, tokens_.get()); who.restricted && !who.who.admin)
    return {grpc::StatusCode::PERMISSION_DENIED, "a backup holds every user's jobs: only an admin may take one"};
  std::unique_lock<std::mutex> lock(one_at_a_time_, std::try_to_lock);
  if (!lock.owns_lock())
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "a backup is already being taken; retry when it is done"};
  return guarded("Backup", data_dir_, [&] { return backup(ctx, writer); });
}

grpc::Status StoreServiceImpl::backup(grpc::ServerContext* ctx, grpc::ServerWriter<v1::BackupChunk>* writer) {
  std::string tmpl = data_dir_ + "/" + kPrefix + "XXXXXX" + kSuffix;
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkstemps(buf.data(), static_cast<int>(std::string(kSuffix).size()));
  if (fd < 0) return {grpc::StatusCode::INTERNAL, "cannot create a snapshot file in " + data_dir_};
  ::close(fd);
  const std::string path = buf.data();
  struct Cleanup {
    std::string p;
    ~Cleanup() { remove_snapshot(p); }
  } cleanup{path};

  store_.backup_to(path);  // throws StoreError: disk full, damage
  std::ifstream in(path, std::ios::binary);
  if (!in) return {grpc::StatusCode::INTERNAL, "cannot read the snapshot " + path};
  uLong crc = crc32(0L, Z_NULL, 0);
  std::int64_t total = 0;
  std::vector<char> chunk(kChunkBytes);
  for (;;) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    crc = crc32(crc, reinterpret_cast<const Bytef*>(chunk.data()), static_cast<uInt>(n));
    total += static_cast<std::int64_t>(n);
    v1::BackupChunk msg;
    msg.set_data(chunk.data(), n);
    if (ctx->IsCancelled() || !writer->Write(msg)) return {grpc::StatusCode::CANCELLED, "the caller went away"};
  }
  v1::BackupChunk last;
  last.set_last(true);
  last.set_total_bytes(total);
  last.set_crc32(static_cast<std::uint32_t>(crc));
  last.set_store_id(store_.store_id());
  last.set_schema_version(store_.schema_version());
  if (!writer->Write(last)) return {grpc::StatusCode::CANCELLED, "the caller went away"};
  spdlog::info("backup: {} bytes of store {} sent", total, last.store_id());
  return grpc::Status::OK;
}

}  // namespace pendular::server
