// The store: the daemon's embedded SQLite database. This module owns every
// SQL statement in Pendular; nothing else includes sqlite3.h.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

struct sqlite3;

namespace pendular::server {

// Raised for any failure of the database itself (open, migrate, query).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Store {
 public:
  // Opens (creating if needed) the database at `path`, sets WAL mode, a busy
  // timeout and foreign keys, and applies pending migrations up to
  // `target_version` (default: the latest). A database newer than this build
  // knows is refused rather than guessed at.
  static std::unique_ptr<Store> open(const std::string& path,
                                     std::optional<int> target_version = std::nullopt);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // The newest schema this build can migrate to.
  static int latest_schema_version();
  // The schema version recorded in the database.
  int schema_version() const;
  // PRAGMA values, exposed so tests can check the connection settings.
  std::string journal_mode() const;
  bool foreign_keys() const;
  int busy_timeout_ms() const;

  // Daemon run log: one row per start, closed on a clean stop. A run left
  // open means the previous daemon died without closing the store.
  std::int64_t begin_run(const std::string& version, const std::string& listen);
  void end_run(std::int64_t run_id);
  // Marks runs that started but never ended as crashed; returns how many.
  // Called once at start-up, before begin_run, so each crash is reported once.
  int reap_crashed_runs();
  // All runs ever marked crashed.
  int crashed_runs() const;

 private:
  explicit Store(sqlite3* db);
  void migrate(std::optional<int> target_version);
  void exec(const std::string& sql);
  std::int64_t query_int(const std::string& sql) const;
  std::string query_text(const std::string& sql) const;

  sqlite3* db_;
};

}  // namespace pendular::server
