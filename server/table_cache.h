// The daemon's bridge tables: an in-memory LRU bounded in bytes, backed by
// the store, keyed by the table's content hash. Concurrent requests for one
// spec build it once; a stored row that fails to load (corrupt, or another
// format or solver version) is rebuilt, never served.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "store.h"
#include "tables/table.h"

namespace pendular::server {

// Where a table handed out came from.
enum class TableSource { memory, store, built, joined };
const char* to_string(TableSource s);

// A failed build, with why (the gRPC layer maps an invalid spec to INVALID_ARGUMENT, a target
// that cannot be met to FAILED_PRECONDITION, a solver fault to INTERNAL).
class TableBuildError : public std::runtime_error {
 public:
  TableBuildError(const std::string& what, tables::BuildFailure failure, std::string field)
      : std::runtime_error(what), failure_(failure), field_(std::move(field)) {}
  tables::BuildFailure failure() const noexcept { return failure_; }
  const std::string& field() const noexcept { return field_; }

 private:
  tables::BuildFailure failure_;
  std::string field_;
};

struct CachedTable {
  std::shared_ptr<const tables::BridgeTable> table;
  std::string id;
  TableSource source = TableSource::built;
  double build_s = 0;  // of this request's build; the stored figure otherwise
};

class TableCache {
 public:
  // `store` must outlive the cache. `max_bytes` bounds the serialised size kept in memory.
  TableCache(Store& store, std::size_t max_bytes, int build_threads);

  // The table for a validated spec: from memory, else the store, else built
  // (and stored). Throws TableBuildError (a std::runtime_error) when the build fails.
  CachedTable get_or_build(const tables::TableSpec& spec, std::function<void(double)> progress = {});
  // A table by id, from memory or the store; nullopt when unknown (or unloadable).
  std::optional<CachedTable> find(const std::string& id);

  bool in_memory(const std::string& id) const;
  std::size_t bytes_in_memory() const;
  std::size_t tables_in_memory() const;
  std::size_t builds() const;  // builds done by this cache (for tests and logs)

 private:
  struct Entry {
    std::shared_ptr<const tables::BridgeTable> table;
    std::size_t bytes = 0;
    std::list<std::string>::iterator lru;
  };
  struct Pending {
    bool done = false;
    std::string error;
    tables::BuildFailure failure = tables::BuildFailure::none;
    std::string field;
    std::condition_variable cv;
  };

  std::shared_ptr<const tables::BridgeTable> from_memory_locked(const std::string& id);
  void insert_locked(const std::string& id, std::shared_ptr<const tables::BridgeTable> t, std::size_t bytes);
  std::shared_ptr<const tables::BridgeTable> load_from_store(const std::string& id, double* build_s,
                                                             std::size_t* bytes);

  Store& store_;
  const std::size_t max_bytes_;
  const int build_threads_;
  mutable std::mutex mu_;
  std::map<std::string, Entry> entries_;
  std::list<std::string> lru_;  // front = most recently used
  std::map<std::string, std::shared_ptr<Pending>> pending_;
  std::size_t bytes_ = 0;
  std::size_t builds_ = 0;
};

}  // namespace pendular::server
