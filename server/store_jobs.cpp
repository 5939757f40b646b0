// The experiment queue's SQL. Part of the store module.
#include <sqlite3.h>

#include "store.h"
#include "store_sql.h"

namespace pendular::server {

using sql::Stmt;

namespace {
constexpr const char* kJobColumns =
    "seq, id, COALESCE(campaign_id, ''), kind, spec, state, priority, attempts, progress, error, "
    "COALESCE(idempotency_key, ''), COALESCE(theta_deg, 0), COALESCE(suction_pa, 0), COALESCE(confining_pa, 0), "
    "COALESCE(seed, 0), created_at, COALESCE(started_at, ''), COALESCE(finished_at, '')";

JobRow read_job(const Stmt& s) {
  JobRow j;
  j.seq = s.int64(0);
  j.id = s.text(1);
  j.campaign_id = s.text(2);
  j.kind = s.text(3);
  j.spec = s.blob(4);
  parse_job_state(s.text(5), j.state);
  j.priority = static_cast<int>(s.int64(6));
  j.attempts = static_cast<int>(s.int64(7));
  j.progress = s.real(8);
  j.error = s.text(9);
  j.idempotency_key = s.text(10);
  j.theta_deg = s.real(11);
  j.suction_pa = s.real(12);
  j.confining_pa = s.real(13);
  j.seed = s.int64(14);
  j.created_at = s.text(15);
  j.started_at = s.text(16);
  j.finished_at = s.text(17);
  return j;
}

std::string select_jobs(const std::string& where) {
  return std::string("SELECT ") + kJobColumns + " FROM jobs " + where;
}

// A transaction that rolls back unless committed.
class Tx {
 public:
  explicit Tx(sqlite3* db) : db_(db) { exec("BEGIN IMMEDIATE"); }
  ~Tx() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec("COMMIT");
    done_ = true;
  }

 private:
  void exec(const char* s) {
    char* err = nullptr;
    if (sqlite3_exec(db_, s, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string m = err ? err : "?";
      sqlite3_free(err);
      throw StoreError(std::string("SQL failed: ") + m);
    }
  }
  sqlite3* db_;
  bool done_ = false;
};

void insert_job_row(sqlite3* db, const JobRow& j) {
  Stmt s(db,
         "INSERT INTO jobs(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, suction_pa, "
         "confining_pa, seed) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, j.id).bind_or_null(2, j.campaign_id).bind(3, j.kind).bind_blob(4, j.spec);
  s.bind(5, static_cast<std::int64_t>(j.priority)).bind_or_null(6, j.idempotency_key);
  s.bind(7, j.theta_deg).bind(8, j.suction_pa).bind(9, j.confining_pa).bind(10, j.seed);
  s.run();
}

}  // namespace

const char* to_string(JobState s) {
  switch (s) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::succeeded: return "succeeded";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
  }
  return "?";
}

bool parse_job_state(const std::string& name, JobState& out) {
  for (JobState s : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed, JobState::cancelled})
    if (name == to_string(s)) {
      out = s;
      return true;
    }
  return false;
}

JobRow Store::insert_job(const JobRow& job, bool* inserted) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  if (!job.idempotency_key.empty()) {
    Stmt s(db_, select_jobs("WHERE idempotency_key = ?").c_str());
    s.bind(1, job.idempotency_key);
    if (s.row()) {
      if (inserted) *inserted = false;
      return read_job(s);
    }
  }
  insert_job_row(db_, job);
  tx.commit();
  if (inserted) *inserted = true;
  return *get_job(job.id);
}

std::vector<std::string> Store::insert_campaign(const std::string& id, const std::string& spec,
                                                const std::string& idempotency_key, const std::vector<JobRow>& jobs,
                                                std::string* campaign_id) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  std::vector<std::string> ids;
  if (!idempotency_key.empty()) {
    Stmt s(db_, "SELECT id FROM campaigns WHERE idempotency_key = ?");
    s.bind(1, idempotency_key);
    if (s.row()) {
      *campaign_id = s.text(0);
      Stmt j(db_, "SELECT id FROM jobs WHERE campaign_id = ? ORDER BY seq");
      j.bind(1, *campaign_id);
      while (j.row()) ids.push_back(j.text(0));
      return ids;
    }
  }
  {
    Stmt s(db_, "INSERT INTO campaigns(id, spec, idempotency_key) VALUES (?, ?, ?)");
    s.bind(1, id).bind_blob(2, spec).bind_or_null(3, idempotency_key);
    s.run();
  }
  for (JobRow j : jobs) {
    j.campaign_id = id;  // a campaign's jobs belong to it, whatever the caller filled in
    insert_job_row(db_, j);
    ids.push_back(j.id);
  }
  tx.commit();
  *campaign_id = id;
  return ids;
}

std::optional<JobRow> Store::get_job(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, select_jobs("WHERE id = ?").c_str());
  s.bind(1, id);
  if (!s.row()) return std::nullopt;
  return read_job(s);
}

std::optional<JobRow> Store::job_by_idempotency_key(const std::string& key) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, select_jobs("WHERE idempotency_key = ?").c_str());
  s.bind(1, key);
  if (!s.row()) return std::nullopt;
  return read_job(s);
}

std::vector<JobRow> Store::list_jobs(const JobFilter& f) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, select_jobs("WHERE seq > ? AND (? = '' OR state = ?) AND (? = '' OR campaign_id = ?) "
                          "ORDER BY seq LIMIT ?")
                  .c_str());
  const std::string state = f.state ? to_string(*f.state) : "";
  s.bind(1, f.after_seq).bind(2, state).bind(3, state).bind(4, f.campaign_id).bind(5, f.campaign_id);
  s.bind(6, static_cast<std::int64_t>(f.limit));
  std::vector<JobRow> out;
  while (s.row()) out.push_back(read_job(s));
  return out;
}

int Store::count_jobs(JobState state) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT COUNT(*) FROM jobs WHERE state = ?");
  s.bind(1, std::string(to_string(state)));
  s.row();
  return static_cast<int>(s.int64(0));
}

std::optional<JobRow> Store::claim_next_job() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  // One statement: the claim is atomic even with several workers.
  Stmt s(db_, (std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, progress = 0, "
                           "started_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
                           "WHERE seq = (SELECT seq FROM jobs WHERE state = 'queued' ORDER BY priority DESC, seq "
                           "LIMIT 1) RETURNING ") +
               kJobColumns)
                  .c_str());
  if (!s.row()) return std::nullopt;
  JobRow j = read_job(s);
  s.run();
  return j;
}

int Store::requeue_running_jobs() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET state = 'queued', progress = 0 WHERE state = 'running'");
  s.run();
  return sqlite3_changes(db_);
}

void Store::set_progress(const std::string& id, double fraction) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET progress = ? WHERE id = ? AND state = 'running'");
  s.bind(1, fraction).bind(2, id);
  s.run();
}

bool Store::complete_job(const std::string& id, const std::string& summary, const std::vector<std::string>& series) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  {
    Stmt s(db_, "UPDATE jobs SET state = 'succeeded', progress = 1, error = '', "
                "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ? AND state = 'running'");
    s.bind(1, id);
    s.run();
    if (sqlite3_changes(db_) != 1) return false;  // rolled back by Tx
  }
  // A re-run replaces, never adds to, what an earlier attempt wrote.
  Stmt(db_, "DELETE FROM job_series WHERE job_id = ?").bind(1, id).run();
  Stmt(db_, "DELETE FROM job_results WHERE job_id = ?").bind(1, id).run();
  Stmt(db_, "INSERT INTO job_results(job_id, summary) VALUES (?, ?)").bind(1, id).bind_blob(2, summary).run();
  Stmt ins(db_, "INSERT INTO job_series(job_id, seq, row) VALUES (?, ?, ?)");
  for (std::size_t i = 0; i < series.size(); ++i) {
    ins.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind_blob(3, series[i]).run();
    ins.reset();
  }
  tx.commit();
  return true;
}

bool Store::end_job(const std::string& id, JobState to, const std::string& error) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET state = ?, error = ?, finished_at = CASE WHEN ? = 'queued' THEN NULL ELSE "
              "strftime('%Y-%m-%dT%H:%M:%fZ','now') END WHERE id = ? AND state = 'running'");
  const std::string st = to_string(to);
  s.bind(1, st).bind(2, error).bind(3, st).bind(4, id);
  s.run();
  return sqlite3_changes(db_) == 1;
}

std::optional<JobState> Store::cancel_queued_job(const std::string& id) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET state = 'cancelled', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
              "WHERE id = ? AND state = 'queued'");
  s.bind(1, id);
  s.run();
  auto j = get_job(id);
  if (!j) return std::nullopt;
  return j->state;
}

std::optional<std::string> Store::job_summary(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT summary FROM job_results WHERE job_id = ?");
  s.bind(1, id);
  if (!s.row()) return std::nullopt;
  return s.blob(0);
}

std::vector<std::string> Store::job_series(const std::string& id, std::int64_t offset, int limit) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT row FROM job_series WHERE job_id = ? ORDER BY seq LIMIT ? OFFSET ?");
  s.bind(1, id).bind(2, static_cast<std::int64_t>(limit)).bind(3, offset);
  std::vector<std::string> out;
  while (s.row()) out.push_back(s.blob(0));
  return out;
}

std::int64_t Store::job_series_count(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT COUNT(*) FROM job_series WHERE job_id = ?");
  s.bind(1, id);
  s.row();
  return s.int64(0);
}

}  // namespace pendular::server
