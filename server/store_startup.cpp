#include "store_startup.h"

#include <spdlog/spdlog.h>

#include <ctime>
#include <filesystem>
#include <optional>

namespace pendular::server {

namespace fs = std::filesystem;

namespace {

std::string utc_stamp() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// -1 when the file does not exist.
std::intmax_t size_of(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return -1;
  const auto n = fs::file_size(path, ec);
  return ec ? -1 : static_cast<std::intmax_t>(n);
}

// Moves the store's files (database, WAL, shared memory, state file) into a
// new DIR/<prefix>-<time>/ and returns that folder, or "" when there were none.
std::string move_aside(const std::string& dir, const std::string& prefix) {
  const std::vector<std::string> names = {"pendular.db", "pendular.db-wal", "pendular.db-shm", "store.state"};
  bool any = false;
  for (const auto& n : names) any = any || size_of(dir + "/" + n) >= 0;
  if (!any) return "";
  std::string target = dir + "/" + prefix + "-" + utc_stamp();
  for (int k = 2; fs::exists(target); ++k) target = dir + "/" + prefix + "-" + utc_stamp() + "-" + std::to_string(k);
  fs::create_directories(target);
  for (const auto& n : names)
    if (size_of(dir + "/" + n) >= 0) fs::rename(dir + "/" + n, target + "/" + n);
  return target;
}

std::string describe(const StoreState& s) {
  return "store " + s.store_id + " (state last written " + (s.written_at.empty() ? "at an unknown time" : s.written_at) +
         (s.clean ? ", after a clean stop)" : ", while a pendulard was running)");
}

std::string ways_out(const std::string& dir, bool salvage) {
  std::string out =
      "To go on, either restore a backup (made with `pendular backup FILE`):\n"
      "    pendulard --data-dir " + dir + " --restore FILE\n";
  if (salvage)
    out += "or copy every row that can still be read into a new store:\n"
           "    pendulard --data-dir " + dir + " --recover\n";
  out += "or start a new, empty store:\n"
         "    pendulard --data-dir " + dir + " --init\n"
         "None deletes anything: the present files are moved to " + dir + "/lost-<time>/ (" + dir +
         "/replaced-<time>/ for --restore).";
  return out;
}

// A new store at `db`: created, migrated, checkpointed so its schema is in
// the main file, and recorded in the state file.
std::unique_ptr<Store> create_store(const std::string& db, const std::string& state_path, StoreState* state) {
  auto store = Store::open(db);
  store->checkpoint();
  state->store_id = store->store_id();
  state->clean = false;
  state->run_id = 0;
  write_store_state(state_path, *state);
  return store;
}

// --recover: the present files go aside, a new store takes every row still
// readable from a scratch copy of them (SQLite may write while reading a WAL;
// the kept originals stay as they were found).
std::unique_ptr<Store> recover_store(const std::string& dir, const std::string& db, const std::string& state_path,
                                     StoreState* state) {
  const std::string kept = move_aside(dir, "lost");
  auto store = create_store(db, state_path, state);
  if (kept.empty() || size_of(kept + "/pendular.db") <= 0) {
    spdlog::warn("--recover: there was no database to read; started new store {}", state->store_id);
    return store;
  }
  const std::string scratch = kept + "/salvage-scratch";
  fs::create_directories(scratch);
  for (const char* n : {"pendular.db", "pendular.db-wal"})
    if (size_of(kept + "/" + n) >= 0) fs::copy_file(kept + "/" + n, scratch + "/" + n);
  for (const auto& line : store->salvage_from(scratch + "/pendular.db")) spdlog::warn("--recover: {}", line);
  std::error_code ec;
  fs::remove_all(scratch, ec);
  store->checkpoint();
  spdlog::warn("--recover: new store {} holds what could be read; the damaged files are kept in {}", state->store_id,
               kept);
  return store;
}

// --restore FILE: a checked copy of the backup replaces the present files.
void restore_backup(const std::string& dir, const std::string& db, const std::string& state_path,
                    const std::string& file) {
  if (size_of(file) <= 0) throw StoreRefused("--restore " + file + ": no such backup file, or it is empty");
  const std::string staging = dir + "/pendular.db.restoring";
  std::error_code ec;
  fs::remove(staging, ec);
  fs::remove(staging + "-wal", ec);
  fs::remove(staging + "-shm", ec);
  fs::copy_file(file, staging);
  StoreState state;
  try {
    auto copy = Store::open(staging);  // migrates an older backup's copy, never the backup itself
    if (auto problems = copy->check(true); !problems.empty())
      throw StoreRefused("--restore " + file + ": the backup fails integrity_check (" + problems +
                         "); pick another backup");
    state.store_id = copy->store_id();
    copy->reap_crashed_runs();  // the run the backup was taken during is over; not this start's crash
    if (!copy->checkpoint()) throw StoreRefused("--restore " + file + ": cannot checkpoint the copy");
  } catch (const StoreError& e) {
    fs::remove(staging, ec);
    throw StoreRefused("--restore " + file + ": not a usable pendulard store (" + e.what() + ")");
  }
  const std::string kept = move_aside(dir, "replaced");
  fs::rename(staging, db);
  state.clean = true;
  write_store_state(state_path, state);
  spdlog::warn("restored store {} from {}{}", state.store_id, file,
               kept.empty() ? "" : "; the files it replaced are kept in " + kept);
}

}  // namespace

std::unique_ptr<DataDirStore> DataDirStore::open(const std::string& dir, const StartupOptions& opt) {
  std::unique_ptr<DataDirStore> out(new DataDirStore());
  out->data_dir_ = dir;
  out->db_path_ = dir + "/pendular.db";
  out->state_path_ = dir + "/store.state";
  const std::string& db = out->db_path_;
  const std::string& state_path = out->state_path_;
  StoreState& state = out->state_;

  if (!opt.restore_from.empty()) restore_backup(dir, db, state_path, opt.restore_from);

  if (opt.init) {
    const std::string kept = move_aside(dir, "lost");
    out->store_ = create_store(db, state_path, &state);
    spdlog::warn("--init: started new, empty store {}{}", state.store_id,
                 kept.empty() ? "" : "; the previous files are kept in " + kept);
    return out;
  }

  std::optional<StoreState> recorded;
  std::string state_error;
  try {
    recorded = read_store_state(state_path);
  } catch (const std::exception& e) {
    state_error = e.what();
  }
  const std::intmax_t db_size = size_of(db);
  const std::intmax_t wal_size = size_of(db + "-wal");

  if (!recorded && state_error.empty() && db_size <= 0) {
    // A new directory (or a first start that died before its state file).
    if (wal_size > 0)
      throw StoreRefused("refusing to start: " + db + " is " + (db_size < 0 ? "missing" : "empty") +
                         " but its WAL holds " + std::to_string(wal_size) +
                         " bytes of a store that was here.\n" + ways_out(dir, false));
    std::error_code ec;
    fs::remove(db, ec);
    fs::remove(db + "-shm", ec);
    fs::remove(db + "-wal", ec);
    out->store_ = create_store(db, state_path, &state);
    spdlog::info("created a new store {} in {}", state.store_id, dir);
    return out;
  }

  if (db_size <= 0) {
    const std::string what = db_size < 0 ? "missing" : "empty (0 bytes)";
    if (!opt.recover)
      throw StoreRefused("refusing to start: the store in " + dir + " is lost. " + db + " is " + what + ", but " +
                         (recorded ? state_path + " says this directory holds " + describe(*recorded)
                                   : state_path + " shows a store was here (" + state_error + ")") +
                         ". Every job and result it held is gone from that file; starting would serve an empty "
                         "store.\n" + ways_out(dir, false));
    out->store_ = recover_store(dir, db, state_path, &state);
    return out;
  }

  if (recorded && !recorded->clean && wal_size < 0 && !opt.recover) {
    // SQLite deletes the WAL only when it closes cleanly; after a crash its
    // absence means it was removed, and with it every transaction committed
    // since the last checkpoint.
    std::string lost = "the transactions it held since the last checkpoint are lost";
    try {
      auto peek = Store::open(db);
      if (recorded->run_id > 0 && !peek->has_run(recorded->run_id))
        lost = "the database does not even hold the start of the last run (" + std::to_string(recorded->run_id) +
               "), so transactions committed since are certainly lost";
    } catch (const StoreError&) {
    }
    throw StoreRefused("refusing to start: the previous pendulard on " + dir +
                       " did not stop cleanly and its write-ahead log " + db + "-wal is gone: " + lost +
                       ". The database alone would look complete but miss them.\n" + ways_out(dir, true) +
                       "\n(--recover keeps what the database holds and starts from it.)");
  }

  std::unique_ptr<Store> store;
  try {
    store = Store::open(db);
  } catch (const StoreError& e) {
    if (e.fault() != StoreFault::corrupt) throw;
    if (!opt.recover)
      throw StoreRefused("refusing to start: " + db + " is damaged (" + e.what() + ").\n" + ways_out(dir, true));
    out->store_ = recover_store(dir, db, state_path, &state);
    return out;
  }
  const std::string problems = store->check(opt.full_check);
  if (!problems.empty()) {
    store.reset();
    if (!opt.recover)
      throw StoreRefused("refusing to start: " + db + " fails SQLite's " +
                         (opt.full_check ? "integrity_check" : "quick_check") + ": " + problems + ".\n" +
                         ways_out(dir, true));
    out->store_ = recover_store(dir, db, state_path, &state);
    return out;
  }
  const std::string id = store->store_id();
  if (recorded && recorded->store_id != id && !opt.recover) {
    throw StoreRefused("refusing to start: " + db + " is store " + id + ", but " + state_path +
                       " says this directory holds " + describe(*recorded) +
                       ": the database was replaced. To start from a backup use --restore FILE, which records it; "
                       "to keep this database as it is, pass --recover.\n" + ways_out(dir, true));
  }
  if (opt.recover) spdlog::warn("--recover: {} passes its check; starting from what it holds", db);
  if (!recorded) {
    spdlog::warn("{} {}; recording store {} in it", state_path,
                 state_error.empty() ? "did not exist (a store made by an older pendulard)" : "was damaged (" +
                                                                                               state_error + ")",
                 id);
  }
  state = recorded.value_or(StoreState{});
  state.store_id = id;
  state.clean = false;
  write_store_state(state_path, state);
  out->store_ = std::move(store);
  return out;
}

DataDirStore::~DataDirStore() = default;

void DataDirStore::mark_running(std::int64_t run_id) {
  state_.run_id = run_id;
  state_.clean = false;
  write_store_state(state_path_, state_);
}

bool DataDirStore::close_cleanly() {
  if (!store_) return true;
  // Clean is written only once the WAL is empty, and before the close
  // removes it: a crash at any point between leaves a state that is true.
  const bool ok = store_->checkpoint();
  if (ok) {
    state_.clean = true;
    try {
      write_store_state(state_path_, state_);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  } else {
    spdlog::warn("the store's WAL could not be checkpointed (disk full?); it is kept and replayed at the next start");
  }
  store_.reset();
  return ok;
}

}  // namespace pendular::server
