// StoreService: `pendular backup`. Takes a checked snapshot of the store into
// a temporary file in the data directory and streams it to the caller.
#pragma once

#include <mutex>
#include <string>

#include "pendular/v1/store.grpc.pb.h"
#include "store.h"

#include "auth.h"

namespace pendular::server {

class StoreServiceImpl final : public pendular::v1::StoreService::Service {
 public:
  // `tokens` (pendulard --tokens): a backup holds every user's jobs, so only an admin may take one.
  StoreServiceImpl(Store& store, std::string data_dir, std::shared_ptr<const TokenTable> tokens = nullptr)
      : store_(store), data_dir_(std::move(data_dir)), tokens_(std::move(tokens)) {}

  grpc::Status Backup(grpc::ServerContext* ctx, const pendular::v1::BackupRequest* req,
                      grpc::ServerWriter<pendular::v1::BackupChunk>* writer) override;

  // Removes snapshot files a killed daemon left in the data directory.
  static void remove_leftovers(const std::string& data_dir);

 private:
  grpc::Status backup(grpc::ServerContext* ctx, grpc::ServerWriter<pendular::v1::BackupChunk>* writer);

  Store& store_;
  const std::string data_dir_;
  std::shared_ptr<const TokenTable> tokens_;
  std::mutex one_at_a_time_;
};

}  // namespace pendular::server
