// The experiment queue's SQL. Part of the store module.
#include <sqlite3.h>

#include "store.h"
#include "store_sql.h"

#include <algorithm>

namespace pendular::server {

using sql::Stmt;
using sql::Tx;

namespace {
constexpr const char* kJobColumns =
    "seq, id, COALESCE(campaign_id, ''), kind, spec, state, priority, attempts, progress, error, "
    "COALESCE(idempotency_key, ''), COALESCE(theta_deg, 0), COALESCE(suction_pa, 0), COALESCE(confining_pa, 0), "
    "COALESCE(seed, 0), created_at, COALESCE(started_at, ''), COALESCE(finished_at, ''), "
    "COALESCE(crc = pendular_crc(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, suction_pa, "
    "confining_pa, seed), 0), owner, executor, slurm_job_id, COALESCE(owner_crc = pendular_crc(id, owner), 0)";

// The checksum of a job row's fields fixed at submit, set right after the insert.
constexpr const char* kSetJobCrc =
    "UPDATE jobs SET crc = pendular_crc(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, "
    "suction_pa, confining_pa, seed), owner_crc = pendular_crc(id, owner) WHERE id = ?";

JobRow read_job(const Stmt& s) {
  JobRow j;
  j.seq = s.int64(0);
  j.id = s.text(1);
  // A damaged row is named, never served with a guessed state or spec.
  if (s.int64(18) != 1 || s.int64(22) != 1)
    throw StoreError("job " + j.id.substr(0, 64) + " fails its checksum: the store is damaged", StoreFault::corrupt,
                     j.id);
  if (!parse_job_state(s.text(5), j.state))
    throw StoreError("job " + j.id.substr(0, 64) + " holds an unknown state: the store is damaged",
                     StoreFault::corrupt, j.id);
  j.campaign_id = s.text(2);
  j.kind = s.text(3);
  j.spec = s.blob(4);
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
  j.owner = s.text(19);
  j.executor = s.text(20);
  j.slurm_job_id = s.text(21);
  return j;
}

std::string select_jobs(const std::string& where) {
  return std::string("SELECT ") + kJobColumns + " FROM jobs " + where;
}

void insert_job_row(sqlite3* db, const JobRow& j) {
  Stmt s(db,
         "INSERT INTO jobs(id, campaign_id, kind, spec, priority, idempotency_key, theta_deg, suction_pa, "
         "confining_pa, seed, owner) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, j.id).bind_or_null(2, j.campaign_id).bind(3, j.kind).bind_blob(4, j.spec);
  s.bind(5, static_cast<std::int64_t>(j.priority)).bind_or_null(6, j.idempotency_key);
  s.bind(7, j.theta_deg).bind(8, j.suction_pa).bind(9, j.confining_pa).bind(10, j.seed).bind(11, j.owner);
  s.run();
  Stmt(db, kSetJobCrc).bind(1, j.id).run();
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

int Store::queued_count_locked() const {
  Stmt s(db_, "SELECT COUNT(*) FROM jobs WHERE state = 'queued'");
  s.row();
  return static_cast<int>(s.int64(0));
}

InsertOutcome Store::insert_job(const JobRow& job, int max_queued, JobRow* out, int* queued_now) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  if (!job.idempotency_key.empty()) {
    Stmt s(db_, select_jobs("WHERE idempotency_key = ?").c_str());
    s.bind(1, job.idempotency_key);
    if (s.row()) {
      if (out) *out = read_job(s);
      return InsertOutcome::existing;
    }
  }
  // Counted inside the write transaction: no other submit can slip in between.
  const int queued = queued_count_locked();
  if (queued_now) *queued_now = queued;
  if (queued + 1 > max_queued) return InsertOutcome::queue_full;
  insert_job_row(db_, job);
  tx.commit();
  if (out) *out = *get_job(job.id);
  return InsertOutcome::inserted;
}

InsertOutcome Store::insert_campaign(const std::string& id, const std::string& spec,
                                     const std::string& idempotency_key, const std::vector<JobRow>& jobs,
                                     int max_queued, std::string* campaign_id, std::vector<std::string>* job_ids,
                                     int* queued_now, const std::string& owner) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  job_ids->clear();
  if (!idempotency_key.empty()) {
    Stmt s(db_, "SELECT id FROM campaigns WHERE idempotency_key = ?");
    s.bind(1, idempotency_key);
    if (s.row()) {
      *campaign_id = s.text(0);
      Stmt j(db_, "SELECT id FROM jobs WHERE campaign_id = ? ORDER BY seq");
      j.bind(1, *campaign_id);
      while (j.row()) job_ids->push_back(j.text(0));
      return InsertOutcome::existing;
    }
  }
  const int queued = queued_count_locked();
  if (queued_now) *queued_now = queued;
  if (static_cast<long long>(queued) + static_cast<long long>(jobs.size()) > max_queued)
    return InsertOutcome::queue_full;
  {
    Stmt s(db_, "INSERT INTO campaigns(id, spec, idempotency_key, owner) VALUES (?, ?, ?, ?)");
    s.bind(1, id).bind_blob(2, spec).bind_or_null(3, idempotency_key).bind(4, owner);
    s.run();
  }
  for (JobRow j : jobs) {
    j.campaign_id = id;  // a campaign's jobs belong to it, whatever the caller filled in
    j.owner = owner;
    insert_job_row(db_, j);
    job_ids->push_back(j.id);
  }
  tx.commit();
  *campaign_id = id;
  return InsertOutcome::inserted;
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
  const std::string where = f.newest_first ? "WHERE (? = 0 OR seq < ?) " : "WHERE (? >= 0 AND seq > ?) ";
  Stmt s(db_, select_jobs(where + "AND (? = '' OR state = ?) AND (? = '' OR campaign_id = ?) "
                                  "AND (? = '' OR owner = ?) AND (? = '' OR executor = ?) ORDER BY seq" +
                          (f.newest_first ? " DESC" : "") + " LIMIT ?")
                  .c_str());
  const std::string state = f.state ? to_string(*f.state) : "";
  s.bind(1, f.after_seq).bind(2, f.after_seq).bind(3, state).bind(4, state).bind(5, f.campaign_id).bind(6, f.campaign_id);
  s.bind(7, f.owner).bind(8, f.owner).bind(9, f.executor).bind(10, f.executor);
  s.bind(11, static_cast<std::int64_t>(f.limit));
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

std::optional<JobRow> Store::claim_next_job(const std::string& executor) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  // One statement: the claim is atomic even with several workers.
  Stmt s(db_, (std::string("UPDATE jobs SET state = 'running', attempts = attempts + 1, progress = 0, "
                           "executor = ?, slurm_job_id = '', "
                           "started_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
                           "WHERE seq = (SELECT seq FROM jobs WHERE state = 'queued' ORDER BY priority DESC, seq "
                           "LIMIT 1) RETURNING ") +
               kJobColumns)
                  .c_str());
  s.bind(1, executor);
  if (!s.row()) return std::nullopt;
  JobRow j = read_job(s);
  s.run();
  return j;
}

int Store::requeue_running_jobs(int max_attempts, int* failed, const std::string& executor) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Tx tx(db_);
  // attempts counts the starts that did not end in a clean stop (end_job
  // gives a shutdown-interrupted one back), so here it is the crash count.
  Stmt f(db_, "UPDATE jobs SET state = 'failed', finished_at = strftime('%Y-%m-%dT%H:%M:%fZ','now'), "
              "error = 'pendulard stopped uncleanly during each of its ' || attempts || ' runs (crashed ' || "
              "attempts || ' times); not retried (pendulard --max-attempts ' || ? || ')' "
              "WHERE state = 'running' AND attempts >= ? AND (? = '' OR executor = ?)");
  f.bind(1, static_cast<std::int64_t>(max_attempts)).bind(2, static_cast<std::int64_t>(max_attempts));
  f.bind(3, executor).bind(4, executor);
  f.run();
  if (failed) *failed = sqlite3_changes(db_);
  Stmt s(db_, "UPDATE jobs SET state = 'queued', progress = 0 WHERE state = 'running' AND (? = '' OR executor = ?)");
  s.bind(1, executor).bind(2, executor);
  s.run();
  const int requeued = sqlite3_changes(db_);
  tx.commit();
  return requeued;
}

bool Store::set_slurm_job_id(const std::string& id, const std::string& slurm_job_id) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET slurm_job_id = ?, executor = 'slurm' WHERE id = ? AND state = 'running'");
  s.bind(1, slurm_job_id).bind(2, id);
  s.run();
  return sqlite3_changes(db_) == 1;
}

void Store::set_attempts(const std::string& id, int attempts) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET attempts = ? WHERE id = ? AND state = 'running' AND attempts < ?");
  s.bind(1, static_cast<std::int64_t>(attempts)).bind(2, id).bind(3, static_cast<std::int64_t>(attempts));
  s.run();
}

std::optional<std::string> Store::campaign_owner(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT owner FROM campaigns WHERE id = ?");
  s.bind(1, id);
  if (!s.row()) return std::nullopt;
  return s.text(0);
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
  Stmt(db_, "INSERT INTO job_results(job_id, summary, series_rows, crc) VALUES (?1, ?2, ?3, pendular_crc(?1, ?2, ?3))")
      .bind(1, id)
      .bind_blob(2, summary)
      .bind(3, static_cast<std::int64_t>(series.size()))
      .run();
  Stmt ins(db_, "INSERT INTO job_series(job_id, seq, row, crc) VALUES (?1, ?2, ?3, pendular_crc(?1, ?2, ?3))");
  for (std::size_t i = 0; i < series.size(); ++i) {
    ins.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind_blob(3, series[i]).run();
    ins.reset();
  }
  tx.commit();
  return true;
}

bool Store::end_job(const std::string& id, JobState to, const std::string& error) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "UPDATE jobs SET state = ?1, error = ?2, finished_at = CASE WHEN ?1 = 'queued' THEN NULL ELSE "
              "strftime('%Y-%m-%dT%H:%M:%fZ','now') END, "
              "attempts = CASE WHEN ?1 = 'queued' THEN MAX(attempts - 1, 0) ELSE attempts END "
              "WHERE id = ?3 AND state = 'running'");
  const std::string st = to_string(to);
  s.bind(1, st).bind(2, error).bind(3, id);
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

std::optional<StoredResults> Store::job_results(const std::string& id) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt s(db_, "SELECT summary, series_rows, COALESCE(crc = pendular_crc(job_id, summary, series_rows), 0) "
              "FROM job_results WHERE job_id = ?");
  s.bind(1, id);
  if (!s.row()) return std::nullopt;
  if (s.int64(2) != 1)
    throw StoreError("the results of job " + id + " fail their checksum: the store is damaged", StoreFault::corrupt,
                     id);
  return StoredResults{s.blob(0), s.int64(1)};
}

std::optional<std::string> Store::job_summary(const std::string& id) const {
  auto r = job_results(id);
  if (!r) return std::nullopt;
  return r->summary;
}

std::vector<std::string> Store::job_series(const std::string& id, std::int64_t offset, int limit) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  const auto header = job_results(id);
  const std::int64_t total = header ? header->series_rows : 0;
  const std::int64_t want = std::max<std::int64_t>(0, std::min<std::int64_t>(limit, total - offset));
  Stmt s(db_, "SELECT seq, row, COALESCE(crc = pendular_crc(job_id, seq, row), 0) FROM job_series "
              "WHERE job_id = ? AND seq >= ? ORDER BY seq LIMIT ?");
  s.bind(1, id).bind(2, offset).bind(3, want);
  std::vector<std::string> out;
  while (s.row()) {
    const std::int64_t seq = s.int64(0);
    const std::int64_t expected = offset + static_cast<std::int64_t>(out.size());
    if (seq != expected)
      throw StoreError("result row " + std::to_string(expected) + " of job " + id + " is missing: the store is damaged",
                       StoreFault::corrupt, id);
    if (s.int64(2) != 1)
      throw StoreError("result row " + std::to_string(seq) + " of job " + id +
                           " fails its checksum: the store is damaged",
                       StoreFault::corrupt, id);
    out.push_back(s.blob(1));
  }
  if (static_cast<std::int64_t>(out.size()) != want)
    throw StoreError("result rows " + std::to_string(offset + static_cast<std::int64_t>(out.size())) + " to " +
                         std::to_string(offset + want - 1) + " of job " + id + " are missing: the store is damaged",
                     StoreFault::corrupt, id);
  return out;
}

std::int64_t Store::job_series_count(const std::string& id) const {
  auto r = job_results(id);
  return r ? r->series_rows : 0;
}

void Store::corrupt_series_for_test(const std::string& id, std::int64_t seq) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  Stmt(db_, "UPDATE job_series SET row = substr(row, 1, length(row) / 2) || x'ff' || substr(row, length(row) / 2 + 2) "
            "WHERE job_id = ? AND seq = ?")
      .bind(1, id)
      .bind(2, seq)
      .run();
}

}  // namespace pendular::server
