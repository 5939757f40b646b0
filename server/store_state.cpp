#include "store_state.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pendular::server {

namespace {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::optional<StoreState> read_store_state(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  StoreState s;
  bool have_id = false, have_clean = false;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw std::runtime_error(path + " is damaged (line '" + line.substr(0, 64) + "')");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "store_id") {
      s.store_id = value;
      have_id = !value.empty();
    } else if (key == "clean") {
      s.clean = value == "true";
      have_clean = value == "true" || value == "false";
    } else if (key == "run_id") {
      try {
        s.run_id = std::stoll(value);
      } catch (...) {
        throw std::runtime_error(path + " is damaged (run_id '" + value.substr(0, 64) + "')");
      }
    } else if (key == "written_at") {
      s.written_at = value;
    }
  }
  if (!have_id || !have_clean) throw std::runtime_error(path + " is damaged (no store_id or clean line)");
  return s;
}

void write_store_state(const std::string& path, const StoreState& state) {
  std::ostringstream text;
  text << "# pendulard's record of the store in this directory; do not edit.\n"
       << "# It tells a lost database from a new one (README: pendulard, store safety).\n"
       << "store_id=" << state.store_id << "\n"
       << "clean=" << (state.clean ? "true" : "false") << "\n"
       << "run_id=" << state.run_id << "\n"
       << "written_at=" << utc_now() << "\n";
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  try {
    write_all(fd, text.str(), tmp);
    if (::fsync(fd) != 0) throw std::runtime_error("cannot sync " + tmp + ": " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot replace " + path + ": " + std::strerror(e));
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace pendular::server
