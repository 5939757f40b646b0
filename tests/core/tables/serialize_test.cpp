#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "fixtures.h"
#include "tables/fnv.h"

namespace pendular::tables {
namespace {

using test::scene_table;

TEST(Serialize, RoundTripIsBitIdentical) {
  const std::vector<std::uint8_t> blob = scene_table().serialize();
  ASSERT_GT(blob.size(), 1000u);
  EXPECT_EQ(std::string(blob.begin(), blob.begin() + 8), "PNDLRTBL");
  std::string err;
  const auto back = BridgeTable::deserialize(blob, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(back->serialize(), blob);
  EXPECT_EQ(back->nodes(), scene_table().nodes());
  EXPECT_EQ(back->stats().max_rel_err, scene_table().stats().max_rel_err);
  EXPECT_EQ(spec_key(back->spec()), spec_key(scene_table().spec()));
  // Same answers, bit for bit.
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> U(0, 1);
  int n = 0;
  while (n < 2000) {
    const double r = 1 + 2 * U(g), u = 3.9 + 8.1 * U(g), d = 0.08 * U(g);
    const BridgeValues a = scene_table().lookup(r, u, d), b = back->lookup(r, u, d);
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.fstar, b.fstar);
    ASSERT_EQ(a.vstar, b.vstar);
    ASSERT_EQ(a.pi_zz, b.pi_zz);
    ASSERT_EQ(a.dstar_rupture, b.dstar_rupture);
    ++n;
  }
}

TEST(Serialize, EveryCorruptedByteIsDetected) {
  const std::vector<std::uint8_t> blob = scene_table().serialize();
  std::vector<std::size_t> positions;
  for (std::size_t i = 0; i < 256 && i < blob.size(); ++i) positions.push_back(i);  // header
  for (std::size_t i = blob.size() - 64; i < blob.size(); ++i) positions.push_back(i);  // tail
  for (std::size_t i = 256; i < blob.size(); i += blob.size() / 1500) positions.push_back(i);
  for (std::size_t p : positions)
    for (std::uint8_t mask : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
      std::vector<std::uint8_t> bad = blob;
      bad[p] ^= mask;
      std::string err;
      ASSERT_FALSE(BridgeTable::deserialize(bad, &err).has_value()) << "byte " << p;
      EXPECT_FALSE(err.empty());
    }
}

TEST(Serialize, TruncatedOrForeignBlobsAreRejected) {
  const std::vector<std::uint8_t> blob = scene_table().serialize();
  std::string err;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{8}, std::size_t{20},
                        std::size_t{300}, blob.size() / 2, blob.size() - 1}) {
    std::vector<std::uint8_t> part(blob.begin(), blob.begin() + static_cast<long>(n));
    EXPECT_FALSE(BridgeTable::deserialize(part, &err).has_value()) << n;
  }
  EXPECT_FALSE(BridgeTable::deserialize(nullptr, 100, &err).has_value());
  std::vector<std::uint8_t> junk(5000);
  std::mt19937 g(3);
  for (auto& b : junk) b = static_cast<std::uint8_t>(g());
  EXPECT_FALSE(BridgeTable::deserialize(junk, &err).has_value());
  EXPECT_NE(err.find("magic"), std::string::npos) << err;
  // Trailing garbage breaks the checksum too.
  std::vector<std::uint8_t> longer = blob;
  longer.push_back(0);
  EXPECT_FALSE(BridgeTable::deserialize(longer, &err).has_value());
  EXPECT_TRUE(BridgeTable().serialize().empty());
}

// A blob that is intact but of another format version is refused with a clear message (the
// checksum is recomputed so that only the version differs).
TEST(Serialize, OtherFormatVersionIsRefused) {
  std::vector<std::uint8_t> blob = scene_table().serialize();
  blob[8] = static_cast<std::uint8_t>(kTableFormatVersion + 1);
  const std::uint64_t h = detail::fnv1a64(blob.data(), blob.size() - 8);
  for (int i = 0; i < 8; ++i) blob[blob.size() - 8 + i] = static_cast<std::uint8_t>(h >> (8 * i));
  std::string err;
  EXPECT_FALSE(BridgeTable::deserialize(blob, &err).has_value());
  EXPECT_NE(err.find("version"), std::string::npos) << err;
}

void reseal(std::vector<std::uint8_t>& blob) {
  const std::uint64_t h = detail::fnv1a64(blob.data(), blob.size() - 8);
  for (int i = 0; i < 8; ++i) blob[blob.size() - 8 + i] = static_cast<std::uint8_t>(h >> (8 * i));
}

// A version-2 blob (the layout before continued branches) is refused, so the daemon's store
// rebuilds it rather than misreading node values stored as logarithms.
TEST(Serialize, VersionTwoBlobIsRefused) {
  std::vector<std::uint8_t> blob = scene_table().serialize();
  ASSERT_EQ(kTableFormatVersion, 3u);
  blob[8] = 2;
  reseal(blob);
  std::string err;
  EXPECT_FALSE(BridgeTable::deserialize(blob, &err).has_value());
  EXPECT_NE(err.find("format version 2"), std::string::npos) << err;
}

// The checksum guards against damage, not against a mis-written blob: a resealed blob with a
// non-finite node value, or a flag byte other than 0 / 1, is refused (found by the fuzz driver).
TEST(Serialize, NonFiniteNodeDataAndBadFlagsAreRefused) {
  const std::vector<std::uint8_t> good = scene_table().serialize();
  for (double v : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    std::vector<std::uint8_t> blob = good;
    // The last f64 before the checksum is the last node's pi_zz.
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int i = 0; i < 8; ++i) blob[blob.size() - 16 + i] = static_cast<std::uint8_t>(bits >> (8 * i));
    reseal(blob);
    std::string err;
    EXPECT_FALSE(BridgeTable::deserialize(blob, &err).has_value()) << v;
    EXPECT_NE(err.find("non-finite"), std::string::npos) << err;
  }
  // The spec's blanket flag: magic, version, solver string, theta, rmin, rmax, suction count and
  // suctions, gamma, accuracy, then the flag.
  const std::size_t solver_len = std::string(kBridgeSolverVersion).size();
  const std::size_t at = 8 + 4 + 4 + solver_len + 3 * 8 + 4 + 8 * scene_table().spec().suctions_pa.size() + 2 * 8;
  std::vector<std::uint8_t> blob = good;
  ASSERT_EQ(blob[at], 0);
  blob[at] = 2;
  reseal(blob);
  std::string err;
  EXPECT_FALSE(BridgeTable::deserialize(blob, &err).has_value());
  EXPECT_NE(err.find("flag"), std::string::npos) << err;
}

}  // namespace
}  // namespace pendular::tables
