// One daemon per data directory: an flock()ed pid file. The kernel drops the
// lock when the process dies, so a crash never leaves a lock that blocks the
// next start; a clean stop also removes the file.
#pragma once

#include <string>

namespace pendular::server {

class DaemonLock {
 public:
  // Throws std::runtime_error naming the holder's pid when the lock is taken.
  explicit DaemonLock(std::string path);
  ~DaemonLock();
  DaemonLock(const DaemonLock&) = delete;
  DaemonLock& operator=(const DaemonLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace pendular::server
