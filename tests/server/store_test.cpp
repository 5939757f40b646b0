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

}  // namespace
