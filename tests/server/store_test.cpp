// The store: connection settings and migrations from every older schema.
#include "store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace {

using pendular::server::Store;
using pendular::server::StoreError;

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pendular-store-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "pendular.db").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Reads one integer straight from the file, bypassing Store.
  long long raw_int(const std::string& sql) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
    long long v = -1;
    if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(db);
    return v;
  }
  bool table_exists(const std::string& name) {
    return raw_int("SELECT COUNT(*) FROM sqlite_master WHERE type='table' AND name='" + name + "'") == 1;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(StoreTest, OpensInWalModeWithBusyTimeoutAndForeignKeys) {
  auto store = Store::open(path_);
  EXPECT_EQ(store->journal_mode(), "wal");
  EXPECT_TRUE(store->foreign_keys());
  EXPECT_GE(store->busy_timeout_ms(), 1000);
}

TEST_F(StoreTest, MigratesFromEmptyToLatest) {
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), Store::latest_schema_version());
  EXPECT_TRUE(table_exists("schema_version"));
  EXPECT_TRUE(table_exists("meta"));
  EXPECT_TRUE(table_exists("daemon_runs"));
}

TEST_F(StoreTest, MigratesFromEachOlderVersion) {
  for (int from = 0; from < Store::latest_schema_version(); ++from) {
    std::filesystem::remove(path_);
    std::filesystem::remove(path_ + "-wal");
    std::filesystem::remove(path_ + "-shm");
    { auto old = Store::open(path_, from); ASSERT_EQ(old->schema_version(), from); }
    EXPECT_EQ(raw_int("SELECT version FROM schema_version"), from);
    auto store = Store::open(path_);
    EXPECT_EQ(store->schema_version(), Store::latest_schema_version()) << "from version " << from;
    EXPECT_TRUE(table_exists("daemon_runs")) << "from version " << from;
    EXPECT_TRUE(table_exists("bridge_tables")) << "from version " << from;
    // Rows written by the older schema survive the upgrade.
    if (from >= 1) {
      EXPECT_EQ(raw_int("SELECT COUNT(*) FROM meta WHERE key='created_at'"), 1);
    }
  }
}

TEST_F(StoreTest, ReopeningIsIdempotent) {
  { auto s = Store::open(path_); }
  auto s = Store::open(path_);
  EXPECT_EQ(s->schema_version(), Store::latest_schema_version());
  EXPECT_EQ(raw_int("SELECT COUNT(*) FROM meta WHERE key='created_at'"), 1);
}

TEST_F(StoreTest, RefusesANewerSchema) {
  { auto s = Store::open(path_); }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE schema_version SET version = 999", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  EXPECT_THROW(Store::open(path_), StoreError);
}

TEST_F(StoreTest, RejectsTargetOutsideKnownVersions) {
  EXPECT_THROW(Store::open(path_, Store::latest_schema_version() + 1), StoreError);
  EXPECT_THROW(Store::open(path_, -1), StoreError);
}

TEST_F(StoreTest, ReapsRunsThatNeverEndedOnce) {
  {
    auto s = Store::open(path_);
    s->begin_run("test", "127.0.0.1:1");  // never ended: a crash
    s->end_run(s->begin_run("test", "127.0.0.1:2"));  // a clean run
  }
  auto s = Store::open(path_);
  EXPECT_EQ(s->reap_crashed_runs(), 1);
  EXPECT_EQ(s->reap_crashed_runs(), 0) << "a crash is reported once";
  auto id = s->begin_run("test", "127.0.0.1:3");
  s->end_run(id);
  EXPECT_EQ(s->reap_crashed_runs(), 0) << "a clean run is not a crash";
  EXPECT_EQ(s->crashed_runs(), 1);
}

TEST_F(StoreTest, CleanCloseLeavesNoWalToReplay) {
  { auto s = Store::open(path_); s->begin_run("test", "x"); }
  std::error_code ec;
  auto size = std::filesystem::file_size(path_ + "-wal", ec);
  EXPECT_TRUE(ec || size == 0) << "WAL holds " << size << " bytes after a clean close";
}

TEST_F(StoreTest, BridgeTableRowsRoundTripAndReplace) {
  auto s = Store::open(path_);
  pendular::server::TableRow row;
  row.id = "00ff00ff00ff00ff";
  row.spec = "theta_deg=20";
  row.format_version = 1;
  row.solver_version = "v";
  row.nodes = 42;
  row.build_s = 1.5;
  row.max_rel_err = 3e-5;
  row.blob = {0, 1, 2, 255, 0, 7};
  s->put_table(row);
  auto got = s->get_table(row.id);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->blob, row.blob);
  EXPECT_EQ(got->nodes, 42);
  EXPECT_DOUBLE_EQ(got->max_rel_err, 3e-5);
  EXPECT_EQ(got->blob_bytes, 6);
  row.nodes = 43;
  s->put_table(row);
  auto list = s->list_tables();
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].nodes, 43);
  EXPECT_TRUE(list[0].blob.empty()) << "listing does not load blobs";
  EXPECT_FALSE(s->get_table("missing"));
  s->corrupt_table_for_test(row.id);
  EXPECT_NE(s->get_table(row.id)->blob, row.blob);
  EXPECT_EQ(s->get_table(row.id)->blob.size(), row.blob.size());
}

TEST_F(StoreTest, PreparedSamplesRoundTripReplaceAndADamagedRowIsFlaggedNeverServedAsGood) {
  auto s = Store::open(path_);
  EXPECT_TRUE(table_exists("prepared_samples"));
  EXPECT_FALSE(s->get_prepared_sample("0123456789abcdef"));
  const std::vector<std::uint8_t> bytes = {'P', 0, 1, 2, 255, 7, 0, 9};
  s->put_prepared_sample("0123456789abcdef", bytes);
  auto got = s->get_prepared_sample("0123456789abcdef");
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->checksum_ok);
  EXPECT_EQ(got->bytes, bytes);
  EXPECT_EQ(got->size, 8);
  EXPECT_FALSE(got->created_at.empty());
  const std::vector<std::uint8_t> other = {9, 9, 9};
  s->put_prepared_sample("0123456789abcdef", other);  // replaces
  s->put_prepared_sample("fedcba9876543210", bytes);
  EXPECT_EQ(s->get_prepared_sample("0123456789abcdef")->bytes, other);
  const auto list = s->list_prepared_samples();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[0].bytes.empty()) << "listing does not load bytes";
  s->corrupt_prepared_sample_for_test("fedcba9876543210");
  got = s->get_prepared_sample("fedcba9876543210");
  ASSERT_TRUE(got);
  EXPECT_FALSE(got->checksum_ok);
  EXPECT_NE(got->bytes, bytes);
  s->put_prepared_sample("fedcba9876543210", bytes);  // the fresh sample over the damaged row
  EXPECT_TRUE(s->get_prepared_sample("fedcba9876543210")->checksum_ok);
  EXPECT_EQ(s->clear_prepared_samples(), 2);
  EXPECT_TRUE(s->list_prepared_samples().empty());
}

pendular::server::JobRow job_row(const std::string& id, int priority = 0, const std::string& key = "") {
  pendular::server::JobRow j;
  j.id = id;
  j.kind = "triaxial";
  j.spec = std::string("spec\0bytes", 10);
  j.priority = priority;
  j.idempotency_key = key;
  return j;
}

using pendular::server::InsertOutcome;

// insert_job with no practical queue limit.
InsertOutcome add(Store& s, const pendular::server::JobRow& j, pendular::server::JobRow* out = nullptr) {
  return s.insert_job(j, 1 << 30, out);
}

TEST_F(StoreTest, QueueIsFifoWithinAPriorityAndHigherPriorityFirst) {
  auto s = Store::open(path_);
  add(*s, job_row("a", 0));
  add(*s, job_row("b", 5));
  add(*s, job_row("c", 0));
  add(*s, job_row("d", 5));
  std::vector<std::string> order;
  while (auto j = s->claim_next_job()) order.push_back(j->id);
  EXPECT_EQ(order, (std::vector<std::string>{"b", "d", "a", "c"}));
  EXPECT_EQ(s->count_jobs(pendular::server::JobState::running), 4);
}

TEST_F(StoreTest, ClaimCountsAttemptsAndKeepsSpecBytes) {
  auto s = Store::open(path_);
  add(*s, job_row("a"));
  auto j = s->claim_next_job();
  ASSERT_TRUE(j);
  EXPECT_EQ(j->attempts, 1);
  EXPECT_EQ(j->spec, std::string("spec\0bytes", 10));
  EXPECT_FALSE(j->started_at.empty());
  EXPECT_EQ(s->requeue_running_jobs(), 1);
  EXPECT_EQ(s->claim_next_job()->attempts, 2);
}

TEST_F(StoreTest, IdempotencyKeyReturnsTheFirstJob) {
  auto s = Store::open(path_);
  pendular::server::JobRow first, again;
  EXPECT_EQ(add(*s, job_row("a", 0, "k"), &first), InsertOutcome::inserted);
  EXPECT_EQ(add(*s, job_row("b", 0, "k"), &again), InsertOutcome::existing);
  EXPECT_EQ(first.id, "a");
  EXPECT_EQ(again.id, "a");
  EXPECT_FALSE(s->get_job("b"));
  EXPECT_EQ(s->job_by_idempotency_key("k")->id, "a");
}

TEST_F(StoreTest, ResultsAreWrittenOnceAndOnlyForRunningJobs) {
  auto s = Store::open(path_);
  add(*s, job_row("a"));
  EXPECT_FALSE(s->complete_job("a", "sum", {"r1"})) << "a queued job cannot complete";
  s->claim_next_job();
  EXPECT_TRUE(s->complete_job("a", "sum", {"r1", "r2"}));
  EXPECT_FALSE(s->complete_job("a", "other", {"x"})) << "a succeeded job is not completed twice";
  EXPECT_EQ(*s->job_summary("a"), "sum");
  EXPECT_EQ(s->job_series("a", 0, 10), (std::vector<std::string>{"r1", "r2"}));
  EXPECT_EQ(s->job_series_count("a"), 2);
  EXPECT_EQ(s->get_job("a")->state, pendular::server::JobState::succeeded);
}

TEST_F(StoreTest, CancelTakesQueuedJobsAtOnceAndLeavesRunningOnes) {
  auto s = Store::open(path_);
  add(*s, job_row("run"));
  add(*s, job_row("wait"));
  s->claim_next_job();
  EXPECT_EQ(*s->cancel_queued_job("wait"), pendular::server::JobState::cancelled);
  EXPECT_EQ(*s->cancel_queued_job("run"), pendular::server::JobState::running);
  EXPECT_FALSE(s->cancel_queued_job("nope"));
  EXPECT_TRUE(s->end_job("run", pendular::server::JobState::cancelled, "by request"));
  EXPECT_FALSE(s->claim_next_job()) << "cancelled jobs never run";
}

TEST_F(StoreTest, CampaignInsertIsAtomicAndIdempotent) {
  auto s = Store::open(path_);
  std::string id;
  std::vector<std::string> ids, again;
  EXPECT_EQ(s->insert_campaign("c1", "spec", "key", {job_row("x"), job_row("y")}, 100, &id, &ids),
            InsertOutcome::inserted);
  EXPECT_EQ(id, "c1");
  EXPECT_EQ(ids, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(s->insert_campaign("c2", "spec", "key", {job_row("z")}, 100, &id, &again), InsertOutcome::existing);
  EXPECT_EQ(id, "c1");
  EXPECT_EQ(again, ids);
  EXPECT_FALSE(s->get_job("z"));
  // A campaign whose jobs collide with an existing id is rolled back whole.
  std::vector<std::string> none;
  EXPECT_THROW(s->insert_campaign("c3", "spec", "", {job_row("w"), job_row("x")}, 100, &id, &none), StoreError);
  EXPECT_FALSE(s->get_job("w"));
}

TEST_F(StoreTest, ListJobsFiltersAndPages) {
  auto s = Store::open(path_);
  for (const char* id : {"j0", "j1", "j2", "j3", "j4"}) add(*s, job_row(id));
  s->claim_next_job();
  pendular::server::JobFilter f;
  f.limit = 2;
  auto page1 = s->list_jobs(f);
  ASSERT_EQ(page1.size(), 2u);
  f.after_seq = page1.back().seq;
  auto page2 = s->list_jobs(f);
  ASSERT_EQ(page2.size(), 2u);
  EXPECT_EQ(page2[0].id, "j2");
  pendular::server::JobFilter running;
  running.state = pendular::server::JobState::running;
  EXPECT_EQ(s->list_jobs(running).size(), 1u);
  // Newest first, paged the other way: j4 j3 | j2 j1 | j0.
  pendular::server::JobFilter newest;
  newest.newest_first = true;
  newest.limit = 2;
  std::vector<std::string> ids;
  for (int page = 0; page < 4; ++page) {
    auto rows = s->list_jobs(newest);
    for (const auto& r : rows) ids.push_back(r.id);
    if (rows.size() < 2) break;
    newest.after_seq = rows.back().seq;
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"j4", "j3", "j2", "j1", "j0"}));
}

}  // namespace

namespace {

using pendular::server::JobState;
using pendular::server::StoreFault;

TEST_F(StoreTest, ResultRowsCarryChecksumsAndADamagedRowIsNamedNeverServed) {
  auto s = Store::open(path_);
  add(*s, job_row("a"));
  s->claim_next_job();
  ASSERT_TRUE(s->complete_job("a", "summary", {"row0", "row1", "row2"}));
  EXPECT_EQ(s->job_results("a")->series_rows, 3);
  s->corrupt_series_for_test("a", 1);
  EXPECT_EQ(s->job_series("a", 0, 1), (std::vector<std::string>{"row0"})) << "rows before the damage still read";
  try {
    s->job_series("a", 0, 10);
    ADD_FAILURE() << "a damaged row was served";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.fault(), StoreFault::corrupt);
    EXPECT_EQ(e.job_id(), "a");
    EXPECT_NE(std::string(e.what()).find("row 1 of job a"), std::string::npos) << e.what();
  }
}

TEST_F(StoreTest, AMissingResultRowIsDamageNotAShortPage) {
  {
    auto s = Store::open(path_);
    add(*s, job_row("a"));
    s->claim_next_job();
    ASSERT_TRUE(s->complete_job("a", "summary", {"r0", "r1", "r2", "r3"}));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DELETE FROM job_series WHERE seq = 2", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  auto s = Store::open(path_);
  EXPECT_THROW(s->job_series("a", 0, 10), StoreError);
  EXPECT_EQ(s->job_series("a", 0, 2).size(), 2u);
}

TEST_F(StoreTest, AJobRowChangedBehindTheStoresBackFailsItsChecksum) {
  {
    auto s = Store::open(path_);
    add(*s, job_row("a"));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE jobs SET spec = x'00'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  auto s = Store::open(path_);
  try {
    s->get_job("a");
    ADD_FAILURE() << "a changed job row was served";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.fault(), StoreFault::corrupt);
    EXPECT_EQ(e.job_id(), "a");
  }
}

TEST_F(StoreTest, QueueLimitIsCheckedInsideTheInsert) {
  auto s = Store::open(path_);
  int queued = -1;
  EXPECT_EQ(s->insert_job(job_row("a"), 2, nullptr, &queued), InsertOutcome::inserted);
  EXPECT_EQ(s->insert_job(job_row("b"), 2, nullptr, &queued), InsertOutcome::inserted);
  EXPECT_EQ(s->insert_job(job_row("c"), 2, nullptr, &queued), InsertOutcome::queue_full);
  EXPECT_EQ(queued, 2);
  EXPECT_FALSE(s->get_job("c"));
  std::string id;
  std::vector<std::string> ids;
  EXPECT_EQ(s->insert_campaign("k", "spec", "", {job_row("d")}, 2, &id, &ids), InsertOutcome::queue_full);
  EXPECT_FALSE(s->get_job("d"));
  s->claim_next_job();  // running jobs do not count
  EXPECT_EQ(s->insert_job(job_row("c"), 2, nullptr), InsertOutcome::inserted);
}

TEST_F(StoreTest, RequeueGivesUpAfterMaxAttemptsAndShutdownsDoNotCount) {
  auto s = Store::open(path_);
  add(*s, job_row("a"));
  s->claim_next_job();  // attempt 1, then a clean stop gives it back
  EXPECT_TRUE(s->end_job("a", JobState::queued, ""));
  EXPECT_EQ(s->get_job("a")->attempts, 0);
  for (int crash = 1; crash <= 2; ++crash) {
    ASSERT_EQ(s->claim_next_job()->attempts, crash);
    int failed = -1;
    EXPECT_EQ(s->requeue_running_jobs(3, &failed), 1);
    EXPECT_EQ(failed, 0);
  }
  ASSERT_EQ(s->claim_next_job()->attempts, 3);
  int failed = -1;
  EXPECT_EQ(s->requeue_running_jobs(3, &failed), 0);
  EXPECT_EQ(failed, 1);
  const auto j = s->get_job("a");
  EXPECT_EQ(j->state, JobState::failed);
  EXPECT_NE(j->error.find("crashed 3 times"), std::string::npos) << j->error;
}

TEST_F(StoreTest, StoreIdCheckAndBackup) {
  auto s = Store::open(path_);
  const std::string id = s->store_id();
  EXPECT_EQ(id.size(), 16u);
  EXPECT_EQ(s->check(false), "");
  EXPECT_EQ(s->check(true), "");
  add(*s, job_row("a"));
  s->claim_next_job();
  ASSERT_TRUE(s->complete_job("a", "sum", {"r"}));
  const std::string copy = (dir_ / "copy.db").string();
  s->backup_to(copy);
  auto b = Store::open(copy);
  EXPECT_EQ(b->store_id(), id) << "a backup is the same store";
  EXPECT_EQ(*b->job_summary("a"), "sum");
  EXPECT_EQ(b->job_series("a", 0, 10), (std::vector<std::string>{"r"}));
}

TEST_F(StoreTest, SalvageCopiesIntactRowsAndFailsJobsWhoseResultsAreIncomplete) {
  const std::string damaged = (dir_ / "damaged.db").string();
  {
    auto s = Store::open(damaged);
    for (const char* id : {"good", "bad"}) {
      add(*s, job_row(id));
      s->claim_next_job();
      ASSERT_TRUE(s->complete_job(id, "sum", {"r0", "r1"}));
    }
    s->corrupt_series_for_test("bad", 0);
  }
  auto fresh = Store::open(path_);
  const auto report = fresh->salvage_from(damaged);
  EXPECT_FALSE(report.empty());
  EXPECT_EQ(fresh->get_job("good")->state, JobState::succeeded);
  EXPECT_EQ(fresh->job_series("good", 0, 10), (std::vector<std::string>{"r0", "r1"}));
  const auto bad = fresh->get_job("bad");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->state, JobState::failed);
  EXPECT_NE(bad->error.find("recovery"), std::string::npos);
  EXPECT_FALSE(fresh->job_results("bad"));
}

}  // namespace

namespace {

TEST_F(StoreTest, SalvageReadsTheWalOfAStoreThatWasNeverClosed) {
  const std::string crashed = (dir_ / "crashed.db").string();
  auto live = Store::open((dir_ / "live.db").string());
  add(*live, job_row("a"));
  live->claim_next_job();
  ASSERT_TRUE(live->complete_job("a", "sum", {"r0"}));
  // A copy of the files as a kill -9 leaves them: the commits are in the WAL only.
  std::filesystem::copy_file(dir_ / "live.db", crashed);
  std::filesystem::copy_file(dir_ / "live.db-wal", crashed + "-wal");
  auto fresh = Store::open(path_);
  fresh->salvage_from(crashed);
  ASSERT_TRUE(fresh->get_job("a"));
  EXPECT_EQ(fresh->get_job("a")->state, pendular::server::JobState::succeeded);
  EXPECT_EQ(fresh->job_series("a", 0, 10), (std::vector<std::string>{"r0"}));
}

}  // namespace

namespace {

using pendular::server::JobFilter;
using pendular::server::JobState;

TEST_F(StoreTest, OwnersAreStoredFilteredAndCheckedLikeTheRestOfTheRow) {
  {
    auto s = Store::open(path_);
    auto a = job_row("a");
    a.owner = "alice";
    add(*s, a);
    auto b = job_row("b");
    b.owner = "bob";
    add(*s, b);
    std::string cid;
    std::vector<std::string> ids;
    ASSERT_EQ(s->insert_campaign("c-1", "spec", "", {job_row("c1"), job_row("c2")}, 100, &cid, &ids, nullptr, "alice"),
              InsertOutcome::inserted);
    EXPECT_EQ(s->get_job("a")->owner, "alice");
    EXPECT_EQ(s->get_job("c2")->owner, "alice") << "a campaign's jobs are its owner's";
    EXPECT_EQ(s->campaign_owner("c-1"), "alice");
    EXPECT_FALSE(s->campaign_owner("c-none"));
    JobFilter f;
    f.owner = "alice";
    EXPECT_EQ(s->list_jobs(f).size(), 3u);
    f.owner = "bob";
    ASSERT_EQ(s->list_jobs(f).size(), 1u);
    EXPECT_EQ(s->list_jobs(f)[0].id, "b");
  }
  // An owner changed behind the store's back is damage, never another user's job.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE jobs SET owner = 'mallory' WHERE id = 'b'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  auto s = Store::open(path_);
  EXPECT_EQ(s->get_job("a")->owner, "alice");
  try {
    s->get_job("b");
    ADD_FAILURE() << "a changed owner was served";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.fault(), StoreFault::corrupt);
    EXPECT_EQ(e.job_id(), "b");
  }
}

TEST_F(StoreTest, SlurmJobsKeepTheirIdAndAreNotRequeuedByARestart) {
  auto s = Store::open(path_);
  add(*s, job_row("local"));
  add(*s, job_row("slurm"));
  auto l = s->claim_next_job();
  ASSERT_EQ(l->id, "local");
  EXPECT_EQ(l->executor, "local");
  auto j = s->claim_next_job("slurm");
  ASSERT_EQ(j->id, "slurm");
  EXPECT_EQ(j->executor, "slurm");
  EXPECT_TRUE(j->slurm_job_id.empty());
  EXPECT_TRUE(s->set_slurm_job_id("slurm", "4242"));
  EXPECT_FALSE(s->set_slurm_job_id("nope", "1"));
  EXPECT_EQ(s->get_job("slurm")->slurm_job_id, "4242");
  s->set_attempts("slurm", 3);
  EXPECT_EQ(s->get_job("slurm")->attempts, 3);
  s->set_attempts("slurm", 2);
  EXPECT_EQ(s->get_job("slurm")->attempts, 3) << "never lowered";
  // A Slurm daemon's restart queues again only what its own workers ran.
  EXPECT_EQ(s->requeue_running_jobs(10, nullptr, "local"), 1);
  EXPECT_EQ(s->get_job("local")->state, JobState::queued);
  EXPECT_EQ(s->get_job("slurm")->state, JobState::running);
  JobFilter f;
  f.state = JobState::running;
  f.executor = "slurm";
  ASSERT_EQ(s->list_jobs(f).size(), 1u);
  // Its result lands once: a second complete finds it succeeded and writes nothing.
  EXPECT_TRUE(s->complete_job("slurm", "summary", {"r0", "r1"}));
  EXPECT_FALSE(s->complete_job("slurm", "other", {"x"}));
  EXPECT_EQ(s->job_series_count("slurm"), 2);
  EXPECT_EQ(s->job_results("slurm")->summary, "summary");
}

}  // namespace
