// Opening the data directory's store at start-up, with the checks that keep
// a lost or damaged store from being served as an empty or partial one.
//
// A new directory (no database, no state file) gets a new store without any
// flag, so a first start just works. A directory whose state file names a
// store that is no longer there (database missing or zero bytes), whose WAL
// vanished after an unclean stop, whose database is another store's, or
// whose database fails SQLite's quick_check (integrity_check on demand), is
// refused with what happened and the ways out:
//   --restore FILE  put a backup (`pendular backup`) in place and start from it;
//   --recover       copy every row still readable into a new store;
//   --init          start a new, empty store.
// No way out deletes anything: replaced files are moved to DIR/lost-<time>/.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "store.h"
#include "store_state.h"

namespace pendular::server {

struct StartupOptions {
  bool init = false;         // --init
  bool recover = false;      // --recover
  bool full_check = false;   // --integrity-check: integrity_check instead of quick_check
  std::string restore_from;  // --restore FILE
};

// pendulard will not start on this store; the text says why and what to do.
class StoreRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DataDirStore {
 public:
  // Throws StoreRefused, or StoreError / std::runtime_error for faults met
  // while opening (unwritable directory, full disk).
  static std::unique_ptr<DataDirStore> open(const std::string& data_dir, const StartupOptions& options);
  ~DataDirStore();

  Store& store() { return *store_; }
  const std::string& db_path() const { return db_path_; }
  // Records this run in the state file (an unclean stop from here on is seen next start).
  void mark_running(std::int64_t run_id);
  // Checkpoints the WAL into the database, records the clean stop, closes the
  // store. False (state left unclean) when the checkpoint could not finish.
  bool close_cleanly();

 private:
  DataDirStore() = default;
  std::unique_ptr<Store> store_;
  std::string data_dir_, db_path_, state_path_;
  StoreState state_;
};

}  // namespace pendular::server
