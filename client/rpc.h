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
enum Exit : int { kOk = 0, kFailure = 1, kUsage = 2, kUnreachable = 3 };

// An error that ends the command: its code is the exit code, its text the one line.
class CliError : public std::runtime_error {
 public:
  CliError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

struct Connection {
  std::string server;
  double timeout_s = 60;
  std::shared_ptr<grpc::Channel> channel;

  // A context whose deadline is `timeout_s` from now.
  std::unique_ptr<grpc::ClientContext> context() const;
};

Connection connect(const std::string& server, double timeout_s);

// Throws CliError for any status but OK: INVALID_ARGUMENT and
// RESOURCE_EXHAUSTED exit 2 with the server's message, UNAVAILABLE exits 3
// with how to start a daemon, anything else exits 1.
void check(const grpc::Status& status, const Connection& conn);

}  // namespace pendular::client
