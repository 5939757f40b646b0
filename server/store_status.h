// One answer per machine fault, the same in every service: what a failed
// store call becomes on the wire, and the guard that keeps any exception from
// escaping a gRPC handler (gRPC would turn it into a bare UNKNOWN).
#pragma once

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <string>

#include "store.h"

namespace pendular::server {

// A full disk is RESOURCE_EXHAUSTED "disk full: <data dir>"; a damaged row or
// page is DATA_LOSS naming the job when one is known (and logged); a busy
// store UNAVAILABLE; anything else INTERNAL with SQLite's words.
grpc::Status store_status(const StoreError& e, const std::string& data_dir);

// User input echoed in an error: at most `max` bytes (never splitting a UTF-8
// character), then "…", so a huge id cannot swell the answer past gRPC's limits.
std::string clip(const std::string& input, std::size_t max = 64);

// Runs `body` (returning grpc::Status); a StoreError becomes store_status, any
// other exception INTERNAL with its text. Both are logged with the RPC's name.
template <class F>
grpc::Status guarded(const char* rpc, const std::string& data_dir, F&& body) noexcept {
  try {
    return body();
  } catch (const StoreError& e) {
    return store_status(e, data_dir);
  } catch (const std::exception& e) {
    try {
      spdlog::error("{}: {}", rpc, e.what());
    } catch (...) {
    }
    return {grpc::StatusCode::INTERNAL, std::string(rpc) + " failed: " + clip(e.what(), 512)};
  } catch (...) {
    return {grpc::StatusCode::INTERNAL, std::string(rpc) + " failed"};
  }
}

}  // namespace pendular::server
