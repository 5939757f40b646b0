#include "table_cache.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>

namespace pendular::server {

const char* to_string(TableSource s) {
  switch (s) {
    case TableSource::memory: return "memory";
    case TableSource::store: return "store";
    case TableSource::built: return "built";
    case TableSource::joined: return "joined";
  }
  return "?";
}

TableCache::TableCache(Store& store, std::size_t max_bytes, int build_threads)
    : store_(store), max_bytes_(max_bytes), build_threads_(build_threads) {}

std::shared_ptr<const tables::BridgeTable> TableCache::from_memory_locked(const std::string& id) {
  auto it = entries_.find(id);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.table;
}

void TableCache::insert_locked(const std::string& id, std::shared_ptr<const tables::BridgeTable> t,
                               std::size_t bytes) {
  if (entries_.count(id)) return;
  lru_.push_front(id);
  entries_[id] = Entry{std::move(t), bytes, lru_.begin()};
  bytes_ += bytes;
  // Evict least recently used, but never the table just inserted: a table
  // larger than the limit is still served, it just is not kept beside others.
  while (bytes_ > max_bytes_ && lru_.size() > 1) {
    const std::string victim = lru_.back();
    lru_.pop_back();
    bytes_ -= entries_[victim].bytes;
    entries_.erase(victim);
    spdlog::info("table cache: evicted {} (limit {} MiB)", victim, max_bytes_ >> 20);
  }
}

std::shared_ptr<const tables::BridgeTable> TableCache::load_from_store(const std::string& id, double* build_s,
                                                                       std::size_t* bytes) {
  std::optional<TableRow> row;
  try {
    row = store_.get_table(id);
  } catch (const StoreError& e) {
    // A damaged page is as good as no row: the table is rebuilt, never guessed at.
    spdlog::warn("table {} cannot be read from the store ({}); it will be rebuilt", id, e.what());
    return nullptr;
  }
  if (!row) return nullptr;
  std::string error;
  auto t = tables::BridgeTable::deserialize(row->blob, &error);
  if (!t) {
    spdlog::warn("table {} in the store cannot be used ({}); it will be rebuilt", id, error);
    return nullptr;
  }
  if (build_s) *build_s = row->build_s;
  if (bytes) *bytes = row->blob.size();
  return std::make_shared<const tables::BridgeTable>(std::move(*t));
}

CachedTable TableCache::get_or_build(const tables::TableSpec& spec, std::function<void(double)> progress) {
  const std::string id = tables::spec_key(spec);
  std::shared_ptr<Pending> pending;
  {
    std::unique_lock<std::mutex> lock(mu_);
    if (auto t = from_memory_locked(id)) return {t, id, TableSource::memory, t->stats().build_s};
    auto it = pending_.find(id);
    if (it != pending_.end()) {
      // Someone is loading or building this spec: wait for it instead of building again.
      pending = it->second;
      pending->cv.wait(lock, [&] { return pending->done; });
      if (!pending->error.empty()) throw TableBuildError(pending->error, pending->failure, pending->field);
      if (auto t = from_memory_locked(id)) return {t, id, TableSource::joined, t->stats().build_s};
      // Evicted already (tiny cache): fall through and take our turn below.
    }
    pending = std::make_shared<Pending>();
    pending_[id] = pending;
  }

  CachedTable out;
  out.id = id;
  std::string error, field;
  tables::BuildFailure failure = tables::BuildFailure::solver;
  try {
    double stored_build_s = 0;
    std::size_t bytes = 0;
    std::shared_ptr<const tables::BridgeTable> table = load_from_store(id, &stored_build_s, &bytes);
    if (table) {
      out.source = TableSource::store;
      out.build_s = stored_build_s;
    } else {
      tables::InputError err;
      tables::BuildFailure why = tables::BuildFailure::none;
      const auto t0 = std::chrono::steady_clock::now();
      auto built = tables::BridgeTable::build(spec, build_threads_, progress, &err, &why);
      if (!built)
        throw TableBuildError(err.message.empty() ? "table build failed" : err.message, why, err.field);
      out.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      table = std::make_shared<const tables::BridgeTable>(std::move(*built));
      out.source = TableSource::built;
      TableRow row;
      row.id = id;
      row.spec = tables::canonical_spec(spec);
      row.format_version = tables::kTableFormatVersion;
      row.solver_version = tables::kBridgeSolverVersion;
      row.nodes = static_cast<std::int64_t>(table->nodes());
      row.build_s = out.build_s;
      row.max_rel_err = table->stats().max_rel_err;
      row.blob = table->serialize();
      bytes = row.blob.size();
      try {
        store_.put_table(row);
      } catch (const StoreError& e) {
        // Served from memory all the same; only a restart has to rebuild it.
        spdlog::warn("table {} built but not stored: {}", id, e.what());
      }
      spdlog::info("table {} built in {:.2f} s: {} nodes, max rel err {:.2e}, {} KiB", id, out.build_s,
                   table->nodes(), table->stats().max_rel_err, row.blob.size() >> 10);
    }
    out.table = table;
    std::lock_guard<std::mutex> lock(mu_);
    if (out.source == TableSource::built) ++builds_;
    insert_locked(id, table, bytes);
  } catch (const TableBuildError& e) {
    error = e.what();
    failure = e.failure();
    field = e.field();
  } catch (const std::exception& e) {
    error = e.what();  // e.g. the store: a machine fault
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending->done = true;
    pending->error = error;
    pending->failure = failure;
    pending->field = field;
    pending_.erase(id);
  }
  pending->cv.notify_all();
  if (!error.empty()) throw TableBuildError(error, failure, field);
  return out;
}

std::optional<CachedTable> TableCache::find(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto t = from_memory_locked(id)) return CachedTable{t, id, TableSource::memory, t->stats().build_s};
  }
  double build_s = 0;
  std::size_t bytes = 0;
  auto t = load_from_store(id, &build_s, &bytes);
  if (!t) return std::nullopt;
  std::lock_guard<std::mutex> lock(mu_);
  insert_locked(id, t, bytes);
  return CachedTable{t, id, TableSource::store, build_s};
}

bool TableCache::in_memory(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return entries_.count(id) > 0;
}

std::size_t TableCache::bytes_in_memory() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}
std::size_t TableCache::tables_in_memory() const {
  std::lock_guard<std::mutex> lock(mu_);
  return entries_.size();
}
std::size_t TableCache::builds() const {
  std::lock_guard<std::mutex> lock(mu_);
  return builds_;
}

}  // namespace pendular::server
