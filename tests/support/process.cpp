#include "process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace pendular::testing {

std::string pendulard_path() { return PENDULARD_PATH; }
std::string pendular_path() { return PENDULAR_PATH; }
std::string pendular_run_path() { return PENDULAR_RUN_PATH; }
std::string source_dir() { return PENDULAR_SOURCE_DIR; }

namespace {

std::vector<char*> c_args(const std::vector<std::string>& v) {
  std::vector<char*> out;
  for (const auto& s : v) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

}  // namespace

RunResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe failed");
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) envs.emplace_back(*e);
  for (const auto& e : env) envs.push_back(e);
  auto args = c_args(argv);
  auto envp = c_args(envs);
  pid_t pid = ::fork();
  if (pid == 0) {
    int devnull = ::open("/dev/null", O_RDONLY);
    ::dup2(devnull, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  RunResult r;
  // Drain both pipes together so a chatty child can never block on a full pipe.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      } else {
        (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Daemon::Daemon(std::vector<std::string> extra_args, std::string data_dir) : data_dir_(std::move(data_dir)) {
  if (data_dir_.empty()) {
    char tmpl[] = "/tmp/pendular-test-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    data_dir_ = tmpl;
    own_dir_ = true;
  }
  err_path_ = data_dir_ + "/pendulard.stderr";
  std::vector<std::string> argv = {pendulard_path(), "--listen", "127.0.0.1:0", "--data-dir", data_dir_,
                                   "--log-level", "info"};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  int out_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  auto args = c_args(argv);
  pid_ = ::fork();
  if (pid_ == 0) {
    int devnull = ::open("/dev/null", O_RDONLY);
    int errfd = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(devnull, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(errfd, 2);
    ::execv(args[0], args.data());
    _exit(127);
  }
  ::close(out_pipe[1]);
  pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
  // Wait for the readiness line, bounded: a daemon that never gets ready fails the test.
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (text.find('\n') == std::string::npos) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{out_pipe[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char buf[256];
    ssize_t n = ::read(out_pipe[0], buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out_pipe[0]);
  const std::string prefix = "listening on ";
  auto pos = text.find(prefix);
  if (pos == std::string::npos) {
    stop(SIGKILL, 5);
    throw std::runtime_error("pendulard did not start: " + stderr_text());
  }
  address_ = text.substr(pos + prefix.size(), text.find('\n', pos) - pos - prefix.size());
}

int Daemon::stop(int sig, double timeout_s) {
  if (pid_ <= 0) return -1000;
  ::kill(pid_, sig);
  pollfd p{pidfd_, POLLIN, 0};
  if (pidfd_ >= 0 && ::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return -1000;
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (pidfd_ >= 0) ::close(pidfd_);
  pidfd_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::string Daemon::stderr_text() const {
  std::ifstream f(err_path_);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

Daemon::~Daemon() {
  if (pid_ > 0) {
    if (stop(SIGTERM, 10) == -1000) stop(SIGKILL, 10);
  }
  if (own_dir_) {
    std::error_code ec;
    std::filesystem::remove_all(data_dir_, ec);
  }
}

}  // namespace pendular::testing
