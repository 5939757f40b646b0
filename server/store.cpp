#include "store.h"

#include <sqlite3.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string_view>
#include <thread>

#include "store_sql.h"

namespace pendular::server {
namespace {

// Numbered migrations. Entry i takes the schema from version i to i + 1.
// Append only: a released migration is never edited, because databases in
// the field have already run it.
constexpr std::array<std::string_view, 7> kMigrations = {
    // 0 -> 1: key/value facts about the store itself.
    R"sql(
      CREATE TABLE meta (
        key   TEXT PRIMARY KEY,
        value TEXT NOT NULL
      );
      INSERT INTO meta(key, value) VALUES ('created_at', strftime('%Y-%m-%dT%H:%M:%fZ','now'));
    )sql",
    // 1 -> 2: one row per daemon run, so an unclean stop is visible later.
    R"sql(
      CREATE TABLE daemon_runs (
        id         INTEGER PRIMARY KEY AUTOINCREMENT,
        version    TEXT NOT NULL,
        listen     TEXT NOT NULL,
        started_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
        stopped_at TEXT,
        outcome    TEXT CHECK (outcome IN ('clean', 'crashed'))  -- NULL while running
      );
    )sql",
    // 2 -> 3: built bridge tables, so a restart serves them without rebuilding.
    R"sql(
      CREATE TABLE bridge_tables (
        id             TEXT PRIMARY KEY,      -- content hash of spec + solver + format version
        spec           TEXT NOT NULL,         -- canonical spec text, for listing
        format_version INTEGER NOT NULL,
        solver_version TEXT NOT NULL,
        nodes          INTEGER NOT NULL,
        build_s        REAL NOT NULL,
        max_rel_err    REAL NOT NULL,
        created_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
        blob           BLOB NOT NULL
      );
    )sql",
    // 3 -> 4: the durable experiment queue, campaigns and results.
    R"sql(
      CREATE TABLE campaigns (
        id              TEXT PRIMARY KEY,
        spec            BLOB NOT NULL,          -- serialised CampaignSpec
        idempotency_key TEXT UNIQUE,
        created_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now'))
      );
      CREATE TABLE jobs (
        seq             INTEGER PRIMARY KEY AUTOINCREMENT,  -- FIFO order
        id              TEXT NOT NULL UNIQUE,
        campaign_id     TEXT REFERENCES campaigns(id),
        kind            TEXT NOT NULL,
        spec            BLOB NOT NULL,          -- serialised ExperimentSpec
        state           TEXT NOT NULL DEFAULT 'queued'
                        CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
        priority        INTEGER NOT NULL DEFAULT 0,
        attempts        INTEGER NOT NULL DEFAULT 0,
        progress        REAL NOT NULL DEFAULT 0,
        error           TEXT NOT NULL DEFAULT '',
        idempotency_key TEXT UNIQUE,
        theta_deg       REAL,                   -- campaign grid coordinates
        suction_pa      REAL,
        confining_pa    REAL,
        seed            INTEGER,
        created_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
        started_at      TEXT,
        finished_at     TEXT
      );
      CREATE INDEX jobs_queue ON jobs(state, priority DESC, seq);
      CREATE INDEX jobs_campaign ON jobs(campaign_id);
      CREATE TABLE job_results (
        job_id  TEXT PRIMARY KEY REFERENCES jobs(id) ON DELETE CASCADE,
        summary BLOB NOT NULL                   -- serialised ResultSummary
      );
      CREATE TABLE job_series (
        job_id TEXT NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
        seq    INTEGER NOT NULL,
        row    BLOB NOT NULL,                   -- serialised SeriesRow
        PRIMARY KEY (job_id, seq)
      );
    )sql",
    // 4 -> 5: checksums, so damaged rows are found at read instead of served,
    // and the store's identity, so a lost or replaced file is told from the
    // one the data directory held. Rows written before get theirs here.
    R"sql(
      ALTER TABLE jobs ADD COLUMN crc INTEGER;
      ALTER TABLE job_results ADD COLUMN series_rows INTEGER NOT NULL DEFAULT 0;
      ALTER TABLE job_results ADD COLUMN crc INTEGER;
      ALTER TABLE job_series ADD COLUMN crc INTEGER;
      UPDATE job_results SET series_rows = (SELECT COUNT(*) FROM job_series s WHERE s.job_id = job_results.job_id);
      UPDATE jobs SET crc = pendular_crc(id, campaign_id, kind, spec, priority, idempotency_key,
                                         theta_deg, suction_pa, confining_pa, seed);
      UPDATE job_results SET crc = pendular_crc(job_id, summary, series_rows);
      UPDATE job_series SET crc = pendular_crc(job_id, seq, row);
      INSERT OR IGNORE INTO meta(key, value) VALUES ('store_id', lower(hex(randomblob(8))));
    )sql",
    // 5 -> 6: who owns a job or campaign (pendulard --tokens), and where a job runs: the executor
    // and, for Slurm, its Slurm job id, so a restarted daemon reattaches instead of resubmitting.
    // The owner has its own checksum (owner_crc), verified at read like the row's.
    R"sql(
      ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT '';
      ALTER TABLE jobs ADD COLUMN owner_crc INTEGER;
      ALTER TABLE jobs ADD COLUMN executor TEXT NOT NULL DEFAULT 'local';
      ALTER TABLE jobs ADD COLUMN slurm_job_id TEXT NOT NULL DEFAULT '';
      ALTER TABLE campaigns ADD COLUMN owner TEXT NOT NULL DEFAULT '';
      UPDATE jobs SET owner_crc = pendular_crc(id, owner);
      CREATE INDEX jobs_owner ON jobs(owner, seq);
    )sql",
    // 6 -> 7: prepared triaxial samples (core/experiments/prepared_sample.h), so the jobs of a
    // campaign that share a preparation run it once. A cache: a lost row costs a preparation.
    R"sql(
      CREATE TABLE prepared_samples (
        key        TEXT PRIMARY KEY,      -- PreparedSampleKey::hex: FNV-1a 64 of what determines it
        bytes      BLOB NOT NULL,         -- encode_prepared_sample
        size       INTEGER NOT NULL,      -- length(bytes)
        crc        INTEGER NOT NULL,      -- pendular_crc(key, bytes)
        created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now'))
      );
    )sql",
};

constexpr int kBusyTimeoutMs = 5000;

// pendular_crc(...): CRC-32 over each argument's storage class and bytes, so
// 1 and '1' and x'31' differ. Integers and reals go in as 8 little-endian bytes.
void crc_function(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  uLong c = crc32(0L, Z_NULL, 0);
  auto put_u64 = [&](std::uint64_t v) {
    unsigned char b[8];
    for (int k = 0; k < 8; ++k) b[k] = static_cast<unsigned char>(v >> (8 * k));
    c = crc32(c, b, 8);
  };
  for (int i = 0; i < argc; ++i) {
    const int type = sqlite3_value_type(argv[i]);
    const unsigned char tag = static_cast<unsigned char>(type);
    c = crc32(c, &tag, 1);
    switch (type) {
      case SQLITE_INTEGER:
        put_u64(static_cast<std::uint64_t>(sqlite3_value_int64(argv[i])));
        break;
      case SQLITE_FLOAT: {
        const double d = sqlite3_value_double(argv[i]);
        std::uint64_t bits = 0;
        std::memcpy(&bits, &d, sizeof bits);
        put_u64(bits);
        break;
      }
      case SQLITE_TEXT:
      case SQLITE_BLOB: {
        const void* p = type == SQLITE_TEXT ? static_cast<const void*>(sqlite3_value_text(argv[i]))
                                            : sqlite3_value_blob(argv[i]);
        const int n = sqlite3_value_bytes(argv[i]);
        put_u64(static_cast<std::uint64_t>(n));
        if (n > 0) c = crc32(c, static_cast<const Bytef*>(p), static_cast<uInt>(n));
        break;
      }
      default:
        break;  // NULL: the tag alone
    }
  }
  sqlite3_result_int64(ctx, static_cast<sqlite3_int64>(c));
}

}  // namespace

const char* to_string(StoreFault f) {
  switch (f) {
    case StoreFault::other: return "other";
    case StoreFault::corrupt: return "corrupt";
    case StoreFault::full: return "full";
    case StoreFault::io: return "io";
    case StoreFault::busy: return "busy";
    case StoreFault::constraint: return "constraint";
  }
  return "?";
}

StoreFault classify_sqlite(int rc, int system_errno) {
  switch (rc & 0xff) {
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return StoreFault::corrupt;
    case SQLITE_FULL:
      return StoreFault::full;
    case SQLITE_IOERR:
      return system_errno == ENOSPC || system_errno == EDQUOT ? StoreFault::full : StoreFault::io;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return StoreFault::busy;
    case SQLITE_CONSTRAINT:
      return StoreFault::constraint;
    default:
      return StoreFault::other;
  }
}

void register_store_functions(sqlite3* db) {
  sqlite3_create_function_v2(db, "pendular_crc", -1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr, crc_function,
                             nullptr, nullptr, nullptr);
}

int Store::latest_schema_version() { return static_cast<int>(kMigrations.size()); }

std::unique_ptr<Store> Store::open(const std::string& path, std::optional<int> target_version) {
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &db,
                           SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                           nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw StoreError("cannot open store " + path + ": " + msg, classify_sqlite(rc, errno));
  }
  std::unique_ptr<Store> store(new Store(db, path));
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  register_store_functions(db);
  // WAL lets readers run while a worker writes results; it must be set
  // outside a transaction, before any migration.
  if (store->query_text("PRAGMA journal_mode=WAL") != "wal")
    throw StoreError("cannot switch store " + path + " to WAL mode");
  store->exec("PRAGMA foreign_keys=ON");
  store->exec("PRAGMA synchronous=NORMAL");
  store->migrate(target_version);
  return store;
}

Store::Store(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}

Store::~Store() {
  // Checkpoint so that a clean stop leaves no -wal file to replay.
  sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
  sqlite3_close(db_);
}

void Store::exec(const std::string& sql) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::exec(db_, sql.c_str());
}

std::int64_t Store::query_int(const std::string& sql) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, sql.c_str());
  return st.row() ? st.int64(0) : 0;
}

std::string Store::query_text(const std::string& sql) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, sql.c_str());
  return st.row() ? st.text(0) : std::string();
}

void Store::migrate(std::optional<int> target_version) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  const int target = target_version.value_or(latest_schema_version());
  if (target < 0 || target > latest_schema_version())
    throw StoreError("schema version " + std::to_string(target) + " is outside [0, " +
                     std::to_string(latest_schema_version()) + "]");
  exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
  if (query_int("SELECT COUNT(*) FROM schema_version") == 0)
    exec("INSERT INTO schema_version(version) VALUES (0)");
  const int current = schema_version();
  if (current > latest_schema_version())
    throw StoreError("store schema version " + std::to_string(current) +
                     " is newer than this pendulard understands (" +
                     std::to_string(latest_schema_version()) + "); upgrade pendulard");
  // One transaction per step: a crash mid-migration leaves the previous
  // version intact, and the next start resumes from there.
  for (int v = current; v < target; ++v) {
    exec("BEGIN IMMEDIATE");
    try {
      exec(std::string(kMigrations[static_cast<std::size_t>(v)]));
      exec("UPDATE schema_version SET version = " + std::to_string(v + 1));
      exec("COMMIT");
    } catch (...) {
      exec("ROLLBACK");
      throw;
    }
  }
}

int Store::schema_version() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return static_cast<int>(query_int("SELECT version FROM schema_version"));
}
std::string Store::store_id() const { return query_text("SELECT value FROM meta WHERE key = 'store_id'"); }

std::string Store::check(bool full) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  std::string out;
  try {
    sql::Stmt st(db_, full ? "PRAGMA integrity_check(10)" : "PRAGMA quick_check(10)");
    while (st.row()) {
      const std::string line = st.text(0);
      if (line == "ok") continue;
      out += (out.empty() ? "" : "; ") + line;
    }
  } catch (const StoreError& e) {
    out += (out.empty() ? "" : "; ") + std::string(e.what());
  }
  return out;
}

bool Store::checkpoint() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr) == SQLITE_OK;
}

void Store::backup_to(const std::string& path) {
  sqlite3* dst = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &dst, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  struct Closer {
    sqlite3* d;
    ~Closer() { sqlite3_close(d); }
  } closer{dst};
  if (rc != SQLITE_OK) sql::fail(dst, rc, "cannot create backup " + path);
  sqlite3_extended_result_codes(dst, 1);
  sqlite3_backup* b = nullptr;
  {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    b = sqlite3_backup_init(dst, "main", db_, "main");
  }
  if (!b) sql::fail(dst, sqlite3_errcode(dst), "backup failed");
  // A few pages per step with the lock released in between: submits and
  // workers are held up for one step at a time, not the whole copy.
  constexpr int kPagesPerStep = 256;
  for (;;) {
    {
      std::lock_guard<std::recursive_mutex> lock(mu_);
      rc = sqlite3_backup_step(b, kPagesPerStep);
    }
    if (rc == SQLITE_DONE) break;
    if (rc == SQLITE_OK) continue;
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    break;
  }
  {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    sqlite3_backup_finish(b);
  }
  if (rc != SQLITE_DONE) {
    // The source's fault when the destination's own state is fine.
    const int dst_rc = sqlite3_extended_errcode(dst);
    throw StoreError(std::string("backup failed: ") + sqlite3_errstr(rc),
                     classify_sqlite(dst_rc != SQLITE_OK ? dst_rc : rc, sqlite3_system_errno(dst)));
  }
  sql::Stmt st(dst, "PRAGMA integrity_check(10)");
  std::string problems;
  while (st.row())
    if (st.text(0) != "ok") problems += (problems.empty() ? "" : "; ") + st.text(0);
  if (!problems.empty()) throw StoreError("backup " + path + " fails integrity_check: " + problems, StoreFault::corrupt);
}

bool Store::has_run(std::int64_t run_id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, "SELECT COUNT(*) FROM daemon_runs WHERE id = ?");
  st.bind(1, run_id);
  return st.row() && st.int64(0) == 1;
}

std::string Store::journal_mode() const { return query_text("PRAGMA journal_mode"); }
bool Store::foreign_keys() const { return query_int("PRAGMA foreign_keys") == 1; }
int Store::busy_timeout_ms() const { return static_cast<int>(query_int("PRAGMA busy_timeout")); }

std::int64_t Store::begin_run(const std::string& version, const std::string& listen) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt(db_, "INSERT INTO daemon_runs(version, listen) VALUES (?, ?)").bind(1, version).bind(2, listen).run();
  return sqlite3_last_insert_rowid(db_);
}

void Store::end_run(std::int64_t run_id) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  exec("UPDATE daemon_runs SET stopped_at = strftime('%Y-%m-%dT%H:%M:%fZ','now'), outcome = 'clean' "
       "WHERE id = " + std::to_string(run_id));
}

int Store::reap_crashed_runs() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  exec("UPDATE daemon_runs SET outcome = 'crashed' WHERE outcome IS NULL");
  return sqlite3_changes(db_);
}

int Store::crashed_runs() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return static_cast<int>(query_int("SELECT COUNT(*) FROM daemon_runs WHERE outcome = 'crashed'"));
}

void Store::put_table(const TableRow& row) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_,
               "INSERT OR REPLACE INTO bridge_tables(id, spec, format_version, solver_version, nodes, build_s, "
               "max_rel_err, blob) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, row.id).bind(2, row.spec).bind(3, row.format_version).bind(4, row.solver_version);
  st.bind(5, row.nodes).bind(6, row.build_s).bind(7, row.max_rel_err);
  st.bind_blob(8, row.blob.data(), row.blob.size());
  st.run();
}

namespace {
constexpr const char* kTableColumns =
    "SELECT id, spec, format_version, solver_version, nodes, build_s, max_rel_err, created_at, length(blob)";

TableRow read_table_row(const sql::Stmt& s, bool with_blob) {
  TableRow row;
  row.id = s.text(0);
  row.spec = s.text(1);
  row.format_version = s.int64(2);
  row.solver_version = s.text(3);
  row.nodes = s.int64(4);
  row.build_s = s.real(5);
  row.max_rel_err = s.real(6);
  row.created_at = s.text(7);
  row.blob_bytes = s.int64(8);
  if (with_blob) {
    const std::string b = s.blob(9);
    row.blob.assign(b.begin(), b.end());
  }
  return row;
}
}  // namespace

std::optional<TableRow> Store::get_table(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, (std::string(kTableColumns) + ", blob FROM bridge_tables WHERE id = ?").c_str());
  st.bind(1, id);
  if (!st.row()) return std::nullopt;
  return read_table_row(st, true);
}

std::vector<TableRow> Store::list_tables() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, (std::string(kTableColumns) + " FROM bridge_tables ORDER BY created_at, id").c_str());
  std::vector<TableRow> out;
  while (st.row()) out.push_back(read_table_row(st, false));
  return out;
}

void Store::corrupt_table_for_test(const std::string& id) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt(db_, "UPDATE bridge_tables SET blob = substr(blob, 1, length(blob) / 2) || x'00' || "
                 "substr(blob, length(blob) / 2 + 2) WHERE id = ?")
      .bind(1, id)
      .run();
}

}  // namespace pendular::server
