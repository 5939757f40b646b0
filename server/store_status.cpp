#include "store_status.h"

namespace pendular::server {

std::string clip(const std::string& input, std::size_t max) {
  if (input.size() <= max) return input;
  std::size_t cut = max;
  // Back off continuation bytes (10xxxxxx) so a multi-byte character stays whole or goes whole.
  while (cut > 0 && (static_cast<unsigned char>(input[cut]) & 0xC0) == 0x80) --cut;
  return input.substr(0, cut) + "…";
}

grpc::Status store_status(const StoreError& e, const std::string& data_dir) {
  switch (e.fault()) {
    case StoreFault::full:
      spdlog::error("disk full: {}: {}", data_dir, e.what());
      return {grpc::StatusCode::RESOURCE_EXHAUSTED,
              "disk full: " + data_dir + " (the store could not write; nothing stored was changed; free space and retry)"};
    case StoreFault::corrupt: {
      const std::string whose = e.job_id().empty() ? "the store" : "the stored data of job " + clip(e.job_id());
      spdlog::error("DATA LOSS: {} is damaged: {}", whose, e.what());
      return {grpc::StatusCode::DATA_LOSS,
              whose + " is damaged (" + clip(e.what(), 256) + "); restore a backup (pendulard --restore FILE) or run "
              "pendulard --recover"};
    }
    case StoreFault::busy:
      spdlog::warn("store busy: {}", e.what());
      return {grpc::StatusCode::UNAVAILABLE, "the store is busy; retry"};
    case StoreFault::io:
      spdlog::error("I/O error on the store in {}: {}", data_dir, e.what());
      return {grpc::StatusCode::INTERNAL, "I/O error on the store in " + data_dir + ": " + clip(e.what(), 256)};
    case StoreFault::constraint:
    case StoreFault::other:
      break;
  }
  spdlog::error("store error: {}", e.what());
  return {grpc::StatusCode::INTERNAL, "store error: " + clip(e.what(), 256)};
}

}  // namespace pendular::server
