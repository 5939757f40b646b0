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

// Raised for any failure of the database itself (open, migrate, query).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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
};

struct JobFilter {
  std::optional<JobState> state;
  std::string campaign_id;
  std::int64_t after_seq = 0;  // pagination: jobs with seq > after_seq
  int limit = 100;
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

  // Daemon run log: one row per start, closed on a clean stop. A run left
  // open means the previous daemon died without closing the store.
  std::int64_t begin_run(const std::string& version, const std::string& listen);
  void end_run(std::int64_t run_id);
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

  // ---- The experiment queue ----
  // Inserts a job, or returns the existing job with the same idempotency key.
  // `inserted` tells which happened.
  JobRow insert_job(const JobRow& job, bool* inserted = nullptr);
  // Inserts a campaign and its jobs in one transaction, or returns the
  // existing campaign's job ids when the key was seen before.
  std::vector<std::string> insert_campaign(const std::string& id, const std::string& spec,
                                           const std::string& idempotency_key, const std::vector<JobRow>& jobs,
                                           std::string* campaign_id);
  std::optional<JobRow> get_job(const std::string& id) const;
  std::optional<JobRow> job_by_idempotency_key(const std::string& key) const;
  std::vector<JobRow> list_jobs(const JobFilter& filter) const;
  int count_jobs(JobState state) const;
  // Moves the next queued job (highest priority, then oldest) to running and
  // counts the attempt; nullopt when the queue is empty.
  std::optional<JobRow> claim_next_job();
  // At start-up: jobs left running by a dead daemon go back to the queue.
  int requeue_running_jobs();
  void set_progress(const std::string& id, double fraction);
  // Writes results and marks the job succeeded in one transaction, only if it
  // is still running (a job cancelled meanwhile keeps no results). Returns
  // whether the job was marked.
  bool complete_job(const std::string& id, const std::string& summary, const std::vector<std::string>& series);
  // running -> failed/cancelled/queued with an error text.
  bool end_job(const std::string& id, JobState to, const std::string& error);
  // queued -> cancelled at once; running jobs are left to their worker. Returns the state after.
  std::optional<JobState> cancel_queued_job(const std::string& id);
  std::optional<std::string> job_summary(const std::string& id) const;
  std::vector<std::string> job_series(const std::string& id, std::int64_t offset, int limit) const;
  std::int64_t job_series_count(const std::string& id) const;

 private:
  explicit Store(sqlite3* db);
  void migrate(std::optional<int> target_version);
  void exec(const std::string& sql);
  std::int64_t query_int(const std::string& sql) const;
  std::string query_text(const std::string& sql) const;

  sqlite3* db_;
  // One connection serves every thread, and SQLite transactions belong to the
  // connection, not the thread: each public call holds this lock so one
  // caller's transaction never swallows another's statements.
  mutable std::recursive_mutex mu_;
};

}  // namespace pendular::server
