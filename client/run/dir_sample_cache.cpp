#include "dir_sample_cache.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace pendular::run {

std::optional<std::vector<std::uint8_t>> DirSampleCache::find(const std::string& key) {
  std::ifstream in(path(key), std::ios::binary);
  if (!in) return std::nullopt;  // not there: a plain miss
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    std::fprintf(stderr, "prepared sample %s: cannot read %s; preparing anew\n", key.c_str(), path(key).c_str());
    return std::nullopt;
  }
  return bytes;
}

void DirSampleCache::put(const std::string& key, const std::vector<std::uint8_t>& bytes) {
  const std::string target = path(key), partial = target + ".partial";
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  bool ok = !ec;
  if (ok) {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();
    ok = static_cast<bool>(out);
  }
  if (ok) std::filesystem::rename(partial, target, ec);
  if (!ok || ec) {
    std::filesystem::remove(partial, ec);
    // The run has its sample; only the next run loses the saving.
    std::fprintf(stderr, "prepared sample: fresh, not stored %s: cannot write %s (disk full?)\n", key.c_str(),
                 target.c_str());
    return;
  }
  std::fprintf(stderr, "prepared sample: fresh, stored %s in %s\n", key.c_str(), dir_.c_str());
}

void DirSampleCache::on_used(const std::string& key) {
  std::fprintf(stderr, "prepared sample: cached %s from %s\n", key.c_str(), dir_.c_str());
}

void DirSampleCache::on_damaged(const std::string& key, const std::string& why) {
  std::fprintf(stderr, "prepared sample %s in %s is unusable (%s); preparing anew and storing over it\n", key.c_str(),
               dir_.c_str(), why.c_str());
}

}  // namespace pendular::run
