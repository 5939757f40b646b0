// The store: the daemon's embedded SQLite database. This module owns every
// SQL statement in Pendular; nothing else includes sqlite3.h.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace pendular::server {

// What kind of machine fault a StoreError is: callers map each to its own
// answer (a full disk is RESOURCE_EXHAUSTED, damage is DATA_LOSS).
enum class StoreFault {
  other,       // a bug or an unexpected SQLite answer
  corrupt,     // SQLite reports a damaged file, or a row fails its checksum
  full,        // no space left on the data directory's file system
  io,          // another I/O error from the operating system
  busy,        // the database stayed locked past the busy timeout
  constraint,  // a UNIQUE or foreign-key rule refused the write
};
const char* to_string(StoreFault f);

// Raised for any failure of the database itself (open, migrate, query).
// `job_id` names the job whose rows failed, when the fault is about one.
class StoreError : public std::runtime_error {
 public:
  explicit StoreError(const std::string& what, StoreFault fault = StoreFault::other, std::string job_id = {})
      : std::runtime_error(what), fault_(fault), job_id_(std::move(job_id)) {}
  StoreFault fault() const { return fault_; }
  const std::string& job_id() const { return job_id_; }

 private:
  StoreFault fault_;
  std::string job_id_;
};

// The fault class of an SQLite result code (extended codes accepted);
// `system_errno` tells a full disk from another I/O error.
StoreFault classify_sqlite(int rc, int system_errno);

// One stored bridge table: its identity and build facts, and the serialised table.
struct TableRow {
  std::string id;
  std::string spec;
  std::int64_t format_version = 0;
  std::string solver_version;
  std::int64_t nodes = 0;
  double build_s = 0;
  double max_rel_err = 0;
  std::string created_at;
  std::int64_t blob_bytes = 0;
  std::vector<std::uint8_t> blob;  // empty in list_tables()
};

// One stored prepared sample (core/experiments/prepared_sample.h): the store keeps its bytes
// opaque, under the key the protocol derived, with a checksum verified at read.
struct PreparedSampleRow {
  std::string key;
  std::int64_t size = 0;
  std::string created_at;
  bool checksum_ok = true;          // false: the row's bytes are not the ones written
  std::vector<std::uint8_t> bytes;  // empty in list_prepared_samples()
};

enum class JobState { queued, running, succeeded, failed, cancelled };
const char* to_string(JobState s);
// Parses a state name; false when it is none of the five.
bool parse_job_state(const std::string& name, JobState& out);

// A job as stored. `spec` and results are opaque bytes to the store: the
// service layer owns their format (serialised protobuf messages).
struct JobRow {
  std::int64_t seq = 0;
  std::string id;
  std::string campaign_id;
  std::string kind;
  std::string spec;
  JobState state = JobState::queued;
  int priority = 0;
  int attempts = 0;
  double progress = 0;
  std::string error;
  std::string idempotency_key;
  double theta_deg = 0, suction_pa = 0, confining_pa = 0;
  std::int64_t seed = 0;
  std::string created_at, started_at, finished_at;
  std::string owner;               // the submitting user (pendulard --tokens), empty without
  std::string executor = "local";  // local or slurm: where its current run is
  std::string slurm_job_id;        // the Slurm job running it, once submitted
};

struct JobFilter {
  std::optional<JobState> state;
  std::string campaign_id;
  std::string owner;     // empty: every owner
  std::string executor;  // empty: every executor
  std::int64_t after_seq = 0;  // pagination: jobs with seq > after_seq (newest_first: seq < after_seq, 0: from the newest)
  int limit = 100;
  bool newest_first = false;   // descending submission order
};

// What insert_job and insert_campaign did.
enum class InsertOutcome {
  inserted,
  existing,    // the idempotency key was seen before: the first job (or campaign) is returned
  queue_full,  // the queue limit would be exceeded: nothing was written
};

// A job's stored results header: the serialised summary and how many series
// rows were written with it (both covered by one checksum).
struct StoredResults {
  std::string summary;
  std::int64_t series_rows = 0;
};

// Thread-safe: calls from several threads are serialised.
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
  const std::string& path() const { return path_; }

  // The store's identity, made once when the schema first reaches version 5
  // and kept by backups: the data directory's state file names it, so a
  // replaced or re-created database is told from the one that was there.
  std::string store_id() const;
  // SQLite's own consistency check: PRAGMA quick_check, or integrity_check
  // when `full`. Empty when the file is sound, else its first complaints.
  std::string check(bool full) const;
  // Copies every committed page into the main file and empties the WAL.
  // False when a reader or a full disk kept it from finishing.
  bool checkpoint();
  // A consistent copy of the whole database at `path` (SQLite's online
  // backup API, a few pages at a time so other calls interleave), checked
  // with integrity_check before it is reported written. Throws StoreError.
  void backup_to(const std::string& path);

  // Copies every row still readable (and whose checksum holds) from the
  // damaged database file at `damaged_path` (a scratch copy: SQLite may
  // replay its WAL into it) into this store, which should be new. Succeeded jobs whose results did not all survive become failed.
  // Returns one line per table saying what was copied and what was lost.
  std::vector<std::string> salvage_from(const std::string& damaged_path);

  // Daemon run log: one row per start, closed on a clean stop. A run left
  // open means the previous daemon died without closing the store.
  std::int64_t begin_run(const std::string& version, const std::string& listen);
  void end_run(std::int64_t run_id);
  bool has_run(std::int64_t run_id) const;
  // Marks runs that started but never ended as crashed; returns how many.
  // Called once at start-up, before begin_run, so each crash is reported once.
  int reap_crashed_runs();
  // All runs ever marked crashed.
  int crashed_runs() const;

  // Bridge tables, keyed by content hash. put_table replaces a row with the same id.
  void put_table(const TableRow& row);
  std::optional<TableRow> get_table(const std::string& id) const;
  std::vector<TableRow> list_tables() const;  // without blobs
  // Flips one byte in the middle of a stored blob: tests use it to check that
  // a corrupt row is detected and rebuilt, never served.
  void corrupt_table_for_test(const std::string& id);

  // Prepared samples, keyed by PreparedSampleKey::hex; put replaces a row with the same key.
  // A row whose checksum fails is returned with checksum_ok false (the caller prepares anew and
  // puts over it), never as good bytes.
  void put_prepared_sample(const std::string& key, const std::vector<std::uint8_t>& bytes);
  std::optional<PreparedSampleRow> get_prepared_sample(const std::string& key) const;
  std::vector<PreparedSampleRow> list_prepared_samples() const;  // without bytes, oldest first
  // Deletes every prepared sample (pendulard --clear-sample-cache); returns how many.
  int clear_prepared_samples();
  // Flips one byte of a stored sample without updating its checksum, as a damaged disk would.
  void corrupt_prepared_sample_for_test(const std::string& key);

  // ---- The experiment queue ----
  // Every job row carries a checksum of the fields fixed at submit (id, kind,
  // spec, campaign, priority, key, grid coordinates); a row that fails it, or
  // holds a state that is none of the five, is a StoreError(corrupt) naming it.
  //
  // Inserts a job, or returns the existing job with the same idempotency key.
  // The queue limit is checked inside the insert's transaction, so concurrent
  // submitters never push the queue past `max_queued` jobs; when it would,
  // nothing is written and `queued_now` tells how many wait.
  InsertOutcome insert_job(const JobRow& job, int max_queued, JobRow* out, int* queued_now = nullptr);
  // Inserts a campaign and its jobs in one transaction (same limit rule), or
  // returns the existing campaign's job ids when the key was seen before.
  InsertOutcome insert_campaign(const std::string& id, const std::string& spec, const std::string& idempotency_key,
                                const std::vector<JobRow>& jobs, int max_queued, std::string* campaign_id,
                                std::vector<std::string>* job_ids, int* queued_now = nullptr,
                                const std::string& owner = {});
  // A campaign's owner; nullopt when there is no such campaign.
  std::optional<std::string> campaign_owner(const std::string& id) const;
  std::optional<JobRow> get_job(const std::string& id) const;
  std::optional<JobRow> job_by_idempotency_key(const std::string& key) const;
  std::vector<JobRow> list_jobs(const JobFilter& filter) const;
  int count_jobs(JobState state) const;
  // Moves the next queued job (highest priority, then oldest) to running and
  // counts the attempt, recording which executor runs it; nullopt when the queue is empty.
  std::optional<JobRow> claim_next_job(const std::string& executor = "local");
  // At start-up: jobs left running by a dead daemon go back to the queue,
  // unless they already had `max_attempts` starts: those end failed ("crashed
  // N times"), so a job that kills the daemon is not retried forever. Returns
  // how many were queued again; `failed` (optional) how many were given up.
  // `executor` non-empty: only jobs of that executor (a Slurm daemon reattaches to its own).
  int requeue_running_jobs(int max_attempts = 1 << 30, int* failed = nullptr, const std::string& executor = {});
  // Records the Slurm job that runs a running job (and executor slurm); false when it is not running.
  bool set_slurm_job_id(const std::string& id, const std::string& slurm_job_id);
  // Raises a running job's attempt count to `attempts` (Slurm requeued it); never lowers it.
  void set_attempts(const std::string& id, int attempts);
  void set_progress(const std::string& id, double fraction);
  // Writes results and marks the job succeeded in one transaction, only if it
  // is still running (a job cancelled meanwhile keeps no results). Returns
  // whether the job was marked. Each row gets its checksum.
  bool complete_job(const std::string& id, const std::string& summary, const std::vector<std::string>& series);
  // running -> failed/cancelled/queued with an error text. Back to queued (a
  // clean shutdown interrupted it) does not count the attempt.
  bool end_job(const std::string& id, JobState to, const std::string& error);
  // queued -> cancelled at once; running jobs are left to their worker. Returns the state after.
  std::optional<JobState> cancel_queued_job(const std::string& id);
  // A job's results header, checksum verified (StoreError(corrupt) naming the
  // job when it fails); nullopt when the job has none.
  std::optional<StoredResults> job_results(const std::string& id) const;
  std::optional<std::string> job_summary(const std::string& id) const;
  // Series rows [offset, offset + limit), each checksum verified, and none
  // missing: a gap is StoreError(corrupt) naming the job, never a short page.
  std::vector<std::string> job_series(const std::string& id, std::int64_t offset, int limit) const;
  // The number of series rows the job's results were written with.
  std::int64_t job_series_count(const std::string& id) const;
  // Overwrites one series row's bytes without updating its checksum, the way
  // a damaged disk would: tests use it.
  void corrupt_series_for_test(const std::string& id, std::int64_t seq);

 private:
  Store(sqlite3* db, std::string path);
  void migrate(std::optional<int> target_version);
  void exec(const std::string& sql);
  std::int64_t query_int(const std::string& sql) const;
  std::string query_text(const std::string& sql) const;
  int queued_count_locked() const;

  sqlite3* db_;
  std::string path_;
  // One connection serves every thread, and SQLite transactions belong to the
  // connection, not the thread: each public call holds this lock so one
  // caller's transaction never swallows another's statements.
  mutable std::recursive_mutex mu_;
};

// Registers pendular_crc(...) on a connection: the checksum every result and
// job row carries (CRC-32 over each argument's type and bytes). Store::open
// does it; tools that open a store file directly (recovery) call it too.
void register_store_functions(sqlite3* db);

}  // namespace pendular::server
