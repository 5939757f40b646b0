#include "sample_store_cache.h"

#include <spdlog/spdlog.h>

namespace pendular::server {

StoreSampleCache::StoreSampleCache(Store& store, std::string job_id, std::string data_dir)
    : store_(store), job_id_(std::move(job_id)), data_dir_(std::move(data_dir)) {}

std::optional<std::vector<std::uint8_t>> StoreSampleCache::find(const std::string& key) {
  try {
    std::optional<PreparedSampleRow> row = store_.get_prepared_sample(key);
    if (!row) return std::nullopt;
    if (!row->checksum_ok) {
      on_damaged(key, "the stored row fails its checksum");
      return std::nullopt;
    }
    return std::move(row->bytes);
  } catch (const StoreError& e) {
    spdlog::warn("job {}: prepared sample {} cannot be read from the store ({}); preparing anew", job_id_, key,
                 e.what());
    return std::nullopt;
  }
}

void StoreSampleCache::put(const std::string& key, const std::vector<std::uint8_t>& bytes) {
  try {
    store_.put_prepared_sample(key, bytes);
    spdlog::info("job {}: prepared sample: fresh, stored {} ({} bytes)", job_id_, key, bytes.size());
  } catch (const StoreError& e) {
    // The job has its sample; only the next job loses the saving.
    spdlog::warn("job {}: prepared sample: fresh, not stored {}: {}{}", job_id_, key, e.what(),
                 e.fault() == StoreFault::full ? " (disk full: " + data_dir_ + ")" : "");
  }
}

void StoreSampleCache::on_used(const std::string& key) {
  spdlog::info("job {}: prepared sample: cached {}", job_id_, key);
}

void StoreSampleCache::on_damaged(const std::string& key, const std::string& why) {
  spdlog::warn("job {}: prepared sample {} in the store is unusable ({}); preparing anew and storing over it", job_id_,
               key, why);
}

}  // namespace pendular::server
