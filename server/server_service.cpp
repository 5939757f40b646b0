#include "server_service.h"

#include <unistd.h>

namespace pendular::server {

grpc::Status ServerServiceImpl::ServerInfo(grpc::ServerContext*, const pendular::v1::ServerInfoRequest*,
                                           pendular::v1::ServerInfoResponse* resp) {
  resp->set_version(info_.version);
  resp->set_git_revision(info_.git_revision);
  resp->set_uptime_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - info_.started).count());
  resp->set_data_dir(info_.data_dir);
  resp->set_workers(info_.workers);
  resp->set_listen(info_.listen);
  resp->set_schema_version(info_.schema_version);
  resp->set_pid(static_cast<std::int32_t>(::getpid()));
  return grpc::Status::OK;
}

}  // namespace pendular::server
