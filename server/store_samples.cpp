// The store's prepared samples (schema 7): opaque bytes under the key core derived, with a row
// checksum. Not copied by salvage_from: a recovered store prepares them anew.
#include "store.h"
#include "store_sql.h"

namespace pendular::server {

namespace {
constexpr const char* kSampleColumns =
    "SELECT key, size, created_at, COALESCE(crc = pendular_crc(key, bytes), 0) AND size = length(bytes)";

PreparedSampleRow read_sample_row(const sql::Stmt& s, bool with_bytes) {
  PreparedSampleRow row;
  row.key = s.text(0);
  row.size = s.int64(1);
  row.created_at = s.text(2);
  row.checksum_ok = s.int64(3) != 0;
  if (with_bytes) {
    const std::string b = s.blob(4);
    row.bytes.assign(b.begin(), b.end());
  }
  return row;
}
}  // namespace

void Store::put_prepared_sample(const std::string& key, const std::vector<std::uint8_t>& bytes) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_,
               "INSERT OR REPLACE INTO prepared_samples(key, bytes, size, crc) "
               "VALUES (?1, ?2, ?3, pendular_crc(?1, ?2))");
  st.bind(1, key).bind_blob(2, bytes.data(), bytes.size()).bind(3, static_cast<std::int64_t>(bytes.size()));
  st.run();
}

std::optional<PreparedSampleRow> Store::get_prepared_sample(const std::string& key) const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, (std::string(kSampleColumns) + ", bytes FROM prepared_samples WHERE key = ?").c_str());
  st.bind(1, key);
  if (!st.row()) return std::nullopt;
  return read_sample_row(st, true);
}

std::vector<PreparedSampleRow> Store::list_prepared_samples() const {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt st(db_, (std::string(kSampleColumns) + " FROM prepared_samples ORDER BY created_at, key").c_str());
  std::vector<PreparedSampleRow> out;
  while (st.row()) out.push_back(read_sample_row(st, false));
  return out;
}

int Store::clear_prepared_samples() {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::exec(db_, "DELETE FROM prepared_samples");
  return sqlite3_changes(db_);
}

void Store::corrupt_prepared_sample_for_test(const std::string& key) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  sql::Stmt(db_, "UPDATE prepared_samples SET bytes = substr(bytes, 1, length(bytes) / 2) || "
                 "x'00' || substr(bytes, length(bytes) / 2 + 2) WHERE key = ?")
      .bind(1, key)
      .run();
}

}  // namespace pendular::server
