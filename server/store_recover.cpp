// Store::salvage: copies every row that can still be read from a damaged
// database into a new one. Part of the store module.
#include <sqlite3.h>

#include <set>

#include "store.h"
#include "store_sql.h"

namespace pendular::server {

namespace {

// Tables in foreign-key order; the schema_version table is the new store's own.
constexpr const char* kSalvageTables[] = {"meta", "daemon_runs", "bridge_tables", "campaigns",
                                          "jobs", "job_results", "job_series"};

// The checksum test of a table's rows in a source that has checksums.
const char* crc_check(const std::string& table) {
  if (table == "jobs")
    return "COALESCE(crc = pendular_crc(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, "
           "suction_pa, confining_pa, seed), 0) AND (owner_crc IS NULL OR owner_crc = pendular_crc(id, owner))";
  if (table == "job_results") return "COALESCE(crc = pendular_crc(job_id, summary, series_rows), 0)";
  if (table == "job_series") return "COALESCE(crc = pendular_crc(job_id, seq, row), 0)";
  return nullptr;
}

std::vector<std::string> columns(sqlite3* db, const std::string& table) {
  std::vector<std::string> out;
  sql::Stmt s(db, ("PRAGMA table_info(" + table + ")").c_str());
  while (s.row()) out.push_back(s.text(1));
  return out;
}

}  // namespace

std::vector<std::string> Store::salvage_from(const std::string& damaged_path) {
  std::vector<std::string> report;
  sqlite3* src = nullptr;
  // Read-write: a WAL left beside it is replayed on open, which a read-only
  // connection without its -shm file cannot do. Callers pass a scratch copy.
  if (sqlite3_open_v2(damaged_path.c_str(), &src, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    report.push_back("cannot open " + damaged_path + ": " + (src ? sqlite3_errmsg(src) : "?") + "; nothing copied");
    sqlite3_close(src);
    return report;
  }
  struct Closer {
    sqlite3* d;
    ~Closer() { sqlite3_close(d); }
  } closer{src};
  register_store_functions(src);
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Tx tx(db_);
  for (const std::string table : kSalvageTables) {
    std::vector<std::string> cols;
    try {
      const auto have = columns(src, table);
      const auto want = columns(db_, table);
      const std::set<std::string> have_set(have.begin(), have.end());
      for (const auto& c : want)
        if (c != "crc" && have_set.count(c)) cols.push_back(c);
      if (cols.empty()) {
        report.push_back(table + ": not readable; nothing copied");
        continue;
      }
      const char* check = have_set.count("crc") ? crc_check(table) : nullptr;
      std::string list, marks;
      for (std::size_t i = 0; i < cols.size(); ++i) {
        list += (i ? ", " : "") + cols[i];
        marks += i ? ", ?" : "?";
      }
      const std::string select = "SELECT rowid, " + list + ", " + (check ? check : "1") + " FROM " + table +
                                 " WHERE rowid > ? ORDER BY rowid";
      sql::Stmt ins(db_, ("INSERT OR IGNORE INTO " + table + "(" + list + ") VALUES (" + marks + ")").c_str());
      std::int64_t last = 0, skip = 1, copied = 0, bad = 0, read_errors = 0;
      bool done = false;
      while (!done) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(src, select.c_str(), -1, &st, nullptr) != SQLITE_OK) {
          sqlite3_finalize(st);
          ++read_errors;
          break;
        }
        sqlite3_bind_int64(st, 1, last);
        for (;;) {
          const int rc = sqlite3_step(st);
          if (rc == SQLITE_DONE) {
            done = true;
            break;
          }
          if (rc != SQLITE_ROW) {
            // A damaged page: step over it by seeking past rowids further and
            // further ahead, until the table's end or too many failures.
            ++read_errors;
            last += skip;
            skip *= 2;
            if (read_errors > 64 || skip > (std::int64_t{1} << 40)) done = true;
            break;
          }
          last = sqlite3_column_int64(st, 0);
          skip = 1;
          const int n = static_cast<int>(cols.size());
          if (sqlite3_column_int64(st, n + 1) != 1) {
            ++bad;
            continue;
          }
          ins.reset();
          for (int i = 0; i < n; ++i) {
            sqlite3_value* v = sqlite3_column_value(st, i + 1);
            ins.bind_value(i + 1, v);
          }
          try {
            ins.run();
            copied += sqlite3_changes(db_);
          } catch (const StoreError&) {
            ++bad;  // a row whose job was lost (foreign key) or whose values break the schema
          }
        }
        sqlite3_finalize(st);
      }
      report.push_back(table + ": " + std::to_string(copied) + " row(s) copied" +
                       (bad ? ", " + std::to_string(bad) + " damaged row(s) left out" : "") +
                       (read_errors ? ", " + std::to_string(read_errors) + " unreadable stretch(es) skipped" : ""));
    } catch (const StoreError& e) {
      report.push_back(table + ": " + e.what() + "; nothing more copied");
    }
  }
  // Rows written before checksums get theirs now; then a succeeded job
  // whose results did not all survive is failed, its partial rows dropped:
  // never a job that looks complete with rows missing.
  sql::exec(db_,
            "UPDATE jobs SET crc = pendular_crc(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, "
            "suction_pa, confining_pa, seed) WHERE crc IS NULL");
  sql::exec(db_, "UPDATE jobs SET owner_crc = pendular_crc(id, owner) WHERE owner_crc IS NULL");
  sql::exec(db_, "UPDATE job_results SET crc = pendular_crc(job_id, summary, series_rows) WHERE crc IS NULL");
  sql::exec(db_, "UPDATE job_series SET crc = pendular_crc(job_id, seq, row) WHERE crc IS NULL");
  sql::exec(db_,
            "CREATE TEMP TABLE lost_results AS SELECT id FROM jobs WHERE state = 'succeeded' AND ("
            "NOT EXISTS (SELECT 1 FROM job_results r WHERE r.job_id = jobs.id) OR "
            "(SELECT series_rows FROM job_results r WHERE r.job_id = jobs.id) != "
            "(SELECT COUNT(*) FROM job_series s WHERE s.job_id = jobs.id))");
  const std::int64_t lost = query_int("SELECT COUNT(*) FROM lost_results");
  sql::exec(db_, "DELETE FROM job_series WHERE job_id IN (SELECT id FROM lost_results)");
  sql::exec(db_, "DELETE FROM job_results WHERE job_id IN (SELECT id FROM lost_results)");
  sql::exec(db_,
            "UPDATE jobs SET state = 'failed', error = 'its results were damaged and lost in a store recovery ("
            "pendulard --recover); submit it again' WHERE id IN (SELECT id FROM lost_results)");
  sql::exec(db_, "DROP TABLE lost_results");
  tx.commit();
  if (lost > 0) report.push_back(std::to_string(lost) + " succeeded job(s) lost results and are now failed");
  return report;
}

}  // namespace pendular::server
