#include "driver.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace pendular::fuzz {

namespace {

// Child -> parent protocol, one line per event: "B <i>\n" before input i, then
// "E <i> <kind> <what-with-newlines-replaced>\n" after it.
void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t k = ::write(fd, s.data() + off, s.size() - off);
    if (k <= 0) ::_exit(3);
    off += static_cast<std::size_t>(k);
  }
}

[[noreturn]] void child_main(int fd, const std::function<std::unique_ptr<Target>()>& make, std::uint64_t seed,
                             std::uint64_t from, std::uint64_t n) {
  std::unique_ptr<Target> t;
  try {
    t = make();
    t->setup();
  } catch (const std::exception& e) {
    write_all(fd, std::string("S ") + e.what() + "\n");
    ::_exit(4);
  }
  write_all(fd, "R\n");
  for (std::uint64_t i = from; i < n; ++i) {
    write_all(fd, "B " + std::to_string(i) + "\n");
    Outcome o;
    try {
      o = t->run(seed, i);
    } catch (const std::exception& e) {
      o = {Outcome::bad, std::string("uncaught exception: ") + e.what()};
    } catch (...) {
      o = {Outcome::bad, "uncaught non-standard exception"};
    }
    std::string what = o.what.substr(0, 600);
    for (char& c : what)
      if (c == '\n' || c == '\r') c = ' ';
    write_all(fd, "E " + std::to_string(i) + " " + std::to_string(static_cast<int>(o.kind)) + " " + what + "\n");
  }
  t.reset();
  ::_exit(0);
}

// Reads one line from fd within timeout_s; false on timeout, EOF or error (*eof set for EOF).
bool read_line(int fd, std::string& buf, std::string& line, double timeout_s, bool* eof) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  *eof = false;
  for (;;) {
    const auto nl = buf.find('\n');
    if (nl != std::string::npos) {
      line = buf.substr(0, nl);
      buf.erase(0, nl + 1);
      return true;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    char tmp[4096];
    const ssize_t k = ::read(fd, tmp, sizeof tmp);
    if (k <= 0) {
      *eof = true;
      return false;
    }
    buf.append(tmp, static_cast<std::size_t>(k));
  }
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) return std::string("signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                   strsignal(WTERMSIG(status)) + ")";
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  return "status " + std::to_string(status);
}

void note(std::vector<std::string>& v, std::size_t cap, std::string s) {
  if (v.size() < cap) v.push_back(std::move(s));
}

}  // namespace

Report run_target(const std::string& name, const std::function<std::unique_ptr<Target>()>& make, std::uint64_t seed,
                  std::uint64_t n, double deadline_s, double setup_s) {
  Report rep;
  rep.target = name;
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t next = 0;
  int setup_failures = 0;
  while (next < n) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      ::close(fds[0]);
      child_main(fds[1], make, seed, next, n);
    }
    ::close(fds[1]);
    std::string buf, line;
    bool eof = false;
    bool ready = read_line(fds[0], buf, line, setup_s, &eof) && line == "R";
    std::int64_t in_flight = -1;
    bool hung = false;
    if (!ready) {
      note(rep.findings, 20, "setup failed: " + line);
      if (++setup_failures >= 3) next = n;  // give up on a target that cannot start
    }
    while (ready) {
      if (!read_line(fds[0], buf, line, in_flight >= 0 ? deadline_s : 30.0, &eof)) {
        hung = !eof;
        break;
      }
      if (line.rfind("B ", 0) == 0) {
        in_flight = std::stoll(line.substr(2));
        continue;
      }
      if (line.rfind("E ", 0) != 0) continue;
      const auto sp1 = line.find(' ', 2), sp2 = line.find(' ', sp1 + 1);
      const std::uint64_t i = std::stoull(line.substr(2, sp1 - 2));
      const int kind = std::stoi(line.substr(sp1 + 1, sp2 - sp1 - 1));
      const std::string what = sp2 == std::string::npos ? "" : line.substr(sp2 + 1);
      ++rep.inputs;
      switch (kind) {
        case Outcome::accepted: ++rep.accepted; break;
        case Outcome::rejected: ++rep.rejected; break;
        case Outcome::bad:
          ++rep.bad;
          note(rep.findings, 20, "input " + std::to_string(i) + ": " + what);
          break;
        default:
          ++rep.known;
          ++rep.known_by_kind[what.substr(0, 60)];
          note(rep.known_findings, 5, "input " + std::to_string(i) + ": " + what);
      }
      in_flight = -1;
      next = i + 1;
    }
    if (hung) ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(fds[0]);
    if (ready && in_flight >= 0) {
      ++rep.inputs;
      if (hung) {
        ++rep.hangs;
        note(rep.findings, 20, "input " + std::to_string(in_flight) + ": hang (over " + std::to_string(deadline_s) + " s)");
      } else {
        ++rep.crashes;
        note(rep.findings, 20, "input " + std::to_string(in_flight) + ": crash, " + describe_exit(status));
      }
      next = static_cast<std::uint64_t>(in_flight) + 1;
    } else if (ready && next < n) {
      note(rep.findings, 20, "child ended between inputs: " + describe_exit(status));
      ++rep.crashes;
      ++next;
    }
  }
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string summary_line(const Report& r) {
  char b[256];
  std::snprintf(b, sizeof b, "%s: %llu inputs, %llu accepted, %llu rejected, %llu crashes, %llu hangs, %llu bad, %llu known, %.1f s",
                r.target.c_str(), static_cast<unsigned long long>(r.inputs), static_cast<unsigned long long>(r.accepted),
                static_cast<unsigned long long>(r.rejected), static_cast<unsigned long long>(r.crashes),
                static_cast<unsigned long long>(r.hangs), static_cast<unsigned long long>(r.bad),
                static_cast<unsigned long long>(r.known), r.wall_s);
  return b;
}

}  // namespace pendular::fuzz
