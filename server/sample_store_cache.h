// The daemon's prepared-sample cache (core/experiments/sample_cache.h) over its store: one per
// job, so that what it logs names the job. Every store fault is logged and becomes a miss (find)
// or a sample not kept (put): the job runs on either way.
#pragma once

#include <string>

#include "experiments/sample_cache.h"
#include "store.h"

namespace pendular::server {

class StoreSampleCache final : public experiments::SampleCache {
 public:
  // `data_dir` names the directory in a disk-full warning.
  StoreSampleCache(Store& store, std::string job_id, std::string data_dir = {});

  std::optional<std::vector<std::uint8_t>> find(const std::string& key) override;
  void put(const std::string& key, const std::vector<std::uint8_t>& bytes) override;
  void on_used(const std::string& key) override;
  void on_damaged(const std::string& key, const std::string& why) override;

 private:
  Store& store_;
  std::string job_id_;
  std::string data_dir_;
};

}  // namespace pendular::server
