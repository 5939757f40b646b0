#include "rpc.h"

namespace pendular::client {

std::unique_ptr<grpc::ClientContext> Connection::context() const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
  return ctx;
}

Connection connect(const std::string& server, double timeout_s) {
  grpc::ChannelArguments args;
  // Fail fast when nothing listens, rather than backing off for the whole deadline.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECEIVE_MESSAGE_LENGTH, 256 * 1024 * 1024);
  return Connection{server, timeout_s,
                    grpc::CreateCustomChannel(server, grpc::InsecureChannelCredentials(), args)};
}

void check(const grpc::Status& status, const Connection& conn) {
  switch (status.error_code()) {
    case grpc::StatusCode::OK:
      return;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
    case grpc::StatusCode::OUT_OF_RANGE:
      throw CliError(kUsage, status.error_message());
    case grpc::StatusCode::UNAVAILABLE:
      throw CliError(kUnreachable, "no pendulard is reachable at " + conn.server +
                                       "; start one with `pendulard --listen " + conn.server +
                                       "` (or deploy/demo.sh), or point --server / $PENDULAR_SERVER at it");
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      throw CliError(kFailure, "pendulard at " + conn.server + " did not answer within " +
                                   std::to_string(static_cast<int>(conn.timeout_s)) + " s (raise --timeout)");
    case grpc::StatusCode::NOT_FOUND:
      throw CliError(kFailure, status.error_message());
    default:
      throw CliError(kFailure, "pendulard error: " + status.error_message());
  }
}

}  // namespace pendular::client
