// TableCache: memory, store and build paths; one build for concurrent
// requests; corrupt rows rebuilt; LRU bound.
#include "table_cache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

namespace {

using pendular::server::Store;
using pendular::server::TableCache;
using pendular::server::TableSource;

// A small, coarse scene: quick to build, still a real table.
pendular::tables::TableSpec small_spec(double theta = 20) {
  pendular::tables::TableSpec s;
  s.theta_deg = theta;
  s.rmin_m = 20e-6;
  s.rmax_m = 30e-6;
  s.suctions_pa = {20e3};
  s.rel_accuracy = 1e-2;
  return s;
}

class TableCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pendular-tc-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "pendular.db").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(TableCacheTest, BuildsOnceThenServesFromMemory) {
  auto store = Store::open(path_);
  TableCache cache(*store, 1 << 30, 2);
  auto a = cache.get_or_build(small_spec());
  EXPECT_EQ(a.source, TableSource::built);
  EXPECT_GT(a.table->nodes(), 0u);
  auto b = cache.get_or_build(small_spec());
  EXPECT_EQ(b.source, TableSource::memory);
  EXPECT_EQ(a.table.get(), b.table.get());
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(cache.builds(), 1u);
}

TEST_F(TableCacheTest, ANewCacheOnTheSameStoreLoadsWithoutBuilding) {
  std::string id;
  double lookup_before = 0;
  {
    auto store = Store::open(path_);
    TableCache cache(*store, 1 << 30, 2);
    auto a = cache.get_or_build(small_spec());
    id = a.id;
    lookup_before = a.table->lookup(1.2, 7.0, 0.0).fstar;
  }
  auto store = Store::open(path_);
  TableCache cache(*store, 1 << 30, 2);
  auto b = cache.get_or_build(small_spec());
  EXPECT_EQ(b.source, TableSource::store);
  EXPECT_EQ(cache.builds(), 0u);
  EXPECT_EQ(b.table->lookup(1.2, 7.0, 0.0).fstar, lookup_before);
  EXPECT_TRUE(cache.find(id));
}

TEST_F(TableCacheTest, CorruptStoredRowIsRebuiltNotServed) {
  std::string id;
  {
    auto store = Store::open(path_);
    TableCache cache(*store, 1 << 30, 2);
    id = cache.get_or_build(small_spec()).id;
    store->corrupt_table_for_test(id);
  }
  auto store = Store::open(path_);
  TableCache cache(*store, 1 << 30, 2);
  EXPECT_FALSE(cache.find(id)) << "a corrupt row must not be served";
  auto again = cache.get_or_build(small_spec());
  EXPECT_EQ(again.source, TableSource::built);
  // The rebuilt row replaced the corrupt one.
  TableCache fresh(*store, 1 << 30, 2);
  EXPECT_EQ(fresh.get_or_build(small_spec()).source, TableSource::store);
}

TEST_F(TableCacheTest, ConcurrentRequestsForOneSpecBuildOnce) {
  auto store = Store::open(path_);
  TableCache cache(*store, 1 << 30, 1);
  std::vector<std::thread> threads;
  std::vector<TableSource> sources(4);
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { sources[i] = cache.get_or_build(small_spec()).source; });
  for (auto& t : threads) t.join();
  EXPECT_EQ(cache.builds(), 1u);
  EXPECT_EQ(std::count(sources.begin(), sources.end(), TableSource::built), 1);
}

TEST_F(TableCacheTest, LeastRecentlyUsedTableIsEvictedPastTheLimit) {
  auto store = Store::open(path_);
  // A limit below two tables' size keeps only the newest in memory.
  TableCache probe(*store, 1 << 30, 2);
  auto first = probe.get_or_build(small_spec(10));
  const std::size_t one = probe.bytes_in_memory();
  TableCache cache(*store, one + one / 2, 2);
  cache.get_or_build(small_spec(10));
  cache.get_or_build(small_spec(30));
  EXPECT_EQ(cache.tables_in_memory(), 1u);
  EXPECT_FALSE(cache.in_memory(first.id));
  // Evicted tables are still found, from the store.
  auto again = cache.find(first.id);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->source, TableSource::store);
}

}  // namespace
