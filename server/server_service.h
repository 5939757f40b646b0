// ServerService: who the daemon is. Translates only; the facts come from
// DaemonInfo, filled in by the daemon at start-up.
#pragma once

#include <chrono>
#include <string>

#include "pendular/v1/server.grpc.pb.h"

namespace pendular::server {

struct DaemonInfo {
  std::string version;
  std::string git_revision;
  std::string data_dir;
  std::string listen;
  int workers = 0;
  int schema_version = 0;
  std::chrono::steady_clock::time_point started;
};

class ServerServiceImpl final : public pendular::v1::ServerService::Service {
 public:
  explicit ServerServiceImpl(DaemonInfo info) : info_(std::move(info)) {}
  void set_listen(std::string listen) { info_.listen = std::move(listen); }

  grpc::Status ServerInfo(grpc::ServerContext* ctx, const pendular::v1::ServerInfoRequest* req,
                          pendular::v1::ServerInfoResponse* resp) override;

 private:
  DaemonInfo info_;
};

}  // namespace pendular::server
