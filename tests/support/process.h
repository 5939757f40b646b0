// Test support: run a program and capture its output, or keep a real
// pendulard running on a free loopback port in a temporary directory.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace pendular::testing {

struct RunResult {
  int exit_code = -1;  // -1 when killed by a signal
  std::string out;
  std::string err;
};

// Runs `argv` to completion with extra environment `env` ("K=V"), stdin closed.
RunResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env = {});

// A pendulard child process. The constructor returns once the daemon prints
// its "listening on" line, so no test ever sleeps to guess at start-up time.
class Daemon {
 public:
  // `data_dir` empty: a fresh temporary directory, removed at destruction.
  explicit Daemon(std::vector<std::string> extra_args = {}, std::string data_dir = {});
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  const std::string& address() const { return address_; }
  const std::string& data_dir() const { return data_dir_; }
  pid_t pid() const { return pid_; }

  // Sends `sig` and waits up to `timeout_s` for the exit; returns the exit
  // code, -signal when killed by one, or -1000 on time-out.
  int stop(int sig, double timeout_s);
  // Everything the daemon wrote to stderr so far (read after stop()).
  std::string stderr_text() const;

 private:
  pid_t pid_ = -1;
  int pidfd_ = -1;
  std::string address_;
  std::string data_dir_;
  std::string err_path_;
  bool own_dir_ = false;
};

// Paths to the built programs, set by CMake.
std::string pendulard_path();
std::string pendular_path();
std::string pendular_run_path();
// The checkout the tests were built from (for deploy/ scripts).
std::string source_dir();

}  // namespace pendular::testing
