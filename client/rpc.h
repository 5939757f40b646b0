// The CLI's side of a call: one channel to the daemon, a deadline per call,
// and the translation of a gRPC status into an exit code and one line.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

namespace pendular::client {

// Exit codes of the CLI: the contract with scripts.
enum Exit : int { kOk = 0, kFailure = 1, kUsage = 2, kUnreachable = 3, kDenied = 4 };

// An error that ends the command: its code is the exit code, its text the one line.
class CliError : public std::runtime_error {
 public:
  CliError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// How to reach a daemon securely: a CA to verify its TLS certificate, a client certificate and key
// when it asks for one (pendulard --tls-client-ca), and a bearer token (pendulard --tokens).
struct Security {
  std::string tls_ca, tls_cert, tls_key, token;
};

struct Connection {
  std::string server;
  double timeout_s = 60;
  std::shared_ptr<grpc::Channel> channel;
  bool tls = false;

  // A context whose deadline is `timeout_s` from now.
  std::unique_ptr<grpc::ClientContext> context() const;
};

// Throws CliError(kUsage) for a file that cannot be read, or a token without --tls-ca.
Connection connect(const std::string& server, double timeout_s, const Security& security = {});

// Throws CliError for any status but OK: INVALID_ARGUMENT and
// RESOURCE_EXHAUSTED exit 2 with the server's message, UNAVAILABLE exits 3
// with how to start a daemon, UNAUTHENTICATED and PERMISSION_DENIED exit 4,
// anything else exits 1.
void check(const grpc::Status& status, const Connection& conn);

}  // namespace pendular::client
