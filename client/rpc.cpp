#include "rpc.h"

#include <fstream>
#include <sstream>

namespace pendular::client {

std::unique_ptr<grpc::ClientContext> Connection::context() const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
  return ctx;
}

namespace {
std::string read_pem(const std::string& flag, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CliError(kUsage, flag + " " + path + " cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

Connection connect(const std::string& server, double timeout_s, const Security& sec) {
  grpc::ChannelArguments args;
  // Fail fast when nothing listens, rather than backing off for the whole deadline.
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECEIVE_MESSAGE_LENGTH, 256 * 1024 * 1024);
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!sec.token.empty() && sec.tls_ca.empty())
    throw CliError(kUsage, "--token needs --tls-ca (or $PENDULAR_TLS_CA): a token is never sent in plaintext");
  if ((sec.tls_cert.empty()) != (sec.tls_key.empty()))
    throw CliError(kUsage, "--tls-cert and --tls-key go together");
  if (!sec.tls_ca.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = read_pem("--tls-ca", sec.tls_ca);
    if (!sec.tls_cert.empty()) {
      ssl.pem_cert_chain = read_pem("--tls-cert", sec.tls_cert);
      ssl.pem_private_key = read_pem("--tls-key", sec.tls_key);
    }
    creds = grpc::SslCredentials(ssl);
    if (!sec.token.empty())
      creds = grpc::CompositeChannelCredentials(creds, grpc::AccessTokenCredentials(sec.token));
  }
  return Connection{server, timeout_s, grpc::CreateCustomChannel(server, creds, args), !sec.tls_ca.empty()};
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
                                       "` (or deploy/demo.sh), or point --server / $PENDULAR_SERVER at it" +
                                       (conn.tls ? "" : "; if it serves TLS, pass --tls-ca FILE (or $PENDULAR_TLS_CA)"));
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      throw CliError(kFailure, "pendulard at " + conn.server + " did not answer within " +
                                   std::to_string(static_cast<int>(conn.timeout_s)) + " s (raise --timeout)");
    case grpc::StatusCode::UNAUTHENTICATED:
      throw CliError(kDenied, "not authenticated by pendulard at " + conn.server + ": " + status.error_message());
    case grpc::StatusCode::PERMISSION_DENIED:
      throw CliError(kDenied, "permission denied: " + status.error_message());
    case grpc::StatusCode::NOT_FOUND:
      throw CliError(kFailure, status.error_message());
    default:
      throw CliError(kFailure, "pendulard error: " + status.error_message());
  }
}

}  // namespace pendular::client
