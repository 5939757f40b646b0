// pendular-run triaxial --sample-cache DIR: prepared samples (core/experiments/sample_cache.h) as
// files DIR/<key>.sample, so a series of runs of one sample and sigma3 (say, one per theta)
// prepares it once. Every file fault is a line on stderr and a miss, never a failed run.
#pragma once

#include <string>

#include "experiments/sample_cache.h"

namespace pendular::run {

class DirSampleCache final : public experiments::SampleCache {
 public:
  explicit DirSampleCache(std::string dir) : dir_(std::move(dir)) {}

  std::optional<std::vector<std::uint8_t>> find(const std::string& key) override;
  // Written to <key>.sample.partial, then renamed: a reader sees a whole file or none.
  void put(const std::string& key, const std::vector<std::uint8_t>& bytes) override;
  void on_used(const std::string& key) override;
  void on_damaged(const std::string& key, const std::string& why) override;

 private:
  std::string path(const std::string& key) const { return dir_ + "/" + key + ".sample"; }
  std::string dir_;
};

}  // namespace pendular::run
