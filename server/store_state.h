// The data directory's state file, store.state: a few lines beside the
// database that say which store the directory holds and whether the last
// daemon closed it cleanly. It is what lets pendulard tell a database that
// was lost (zero bytes, deleted, or its WAL gone after a crash) from a
// directory that never had one: SQLite alone would open either as empty.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pendular::server {

struct StoreState {
  std::string store_id;     // meta.store_id of the database this directory holds
  bool clean = false;       // the last daemon checkpointed and closed it (no WAL to replay)
  std::int64_t run_id = 0;  // daemon_runs row of the last start (0: none yet)
  std::string written_at;   // UTC, when this file was last written
};

// nullopt when the file does not exist; throws std::runtime_error when it
// exists but cannot be read or parsed.
std::optional<StoreState> read_store_state(const std::string& path);
// Replaces the file atomically (temporary file, fsync, rename, fsync of the
// directory), so a crash leaves the old state or the new, never half of one.
// Throws std::runtime_error.
void write_store_state(const std::string& path, const StoreState& state);

}  // namespace pendular::server
