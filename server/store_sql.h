// Internal to the store module: a prepared statement that finalises itself
// and binds by position. Nothing outside store*.cpp includes this.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "store.h"

namespace pendular::server::sql {

// Throws the StoreError for a failed call on `db`, classified by its result code.
[[noreturn]] inline void fail(sqlite3* db, int rc, const std::string& what) {
  const int ext = sqlite3_extended_errcode(db);
  throw StoreError(what + ": " + sqlite3_errmsg(db), classify_sqlite(ext ? ext : rc, sqlite3_system_errno(db)));
}

// Runs statements with no result rows; throws a classified StoreError.
inline void exec(sqlite3* db, const char* text) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, text, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    const int ext = sqlite3_extended_errcode(db);
    throw StoreError("SQL failed: " + msg, classify_sqlite(ext ? ext : rc, sqlite3_system_errno(db)));
  }
}

// A transaction that rolls back unless committed. IMMEDIATE takes the write
// lock at once, so a check made inside it (the queue limit) still holds at commit.
class Tx {
 public:
  explicit Tx(sqlite3* db) : db_(db) { exec(db_, "BEGIN IMMEDIATE"); }
  ~Tx() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Tx(const Tx&) = delete;
  Tx& operator=(const Tx&) = delete;
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

class Stmt {
 public:
  Stmt(sqlite3* db, const char* text) : db_(db) {
    const int rc = sqlite3_prepare_v2(db, text, -1, &s_, nullptr);
    if (rc != SQLITE_OK) fail(db, rc, "SQL prepare failed");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind_blob(int i, const void* data, std::size_t size) {
    sqlite3_bind_blob64(s_, i, data, size, SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind_blob(int i, const std::string& bytes) { return bind_blob(i, bytes.data(), bytes.size()); }
  Stmt& bind_value(int i, const sqlite3_value* v) {
    sqlite3_bind_value(s_, i, v);
    return *this;
  }
  Stmt& bind_null(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  // A nullable text: empty binds NULL (so UNIQUE ignores it).
  Stmt& bind_or_null(int i, const std::string& v) { return v.empty() ? bind_null(i) : bind(i, v); }

  // True while there is a row.
  bool row() {
    int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, rc, "SQL failed");
  }
  void run() {
    while (row()) {
    }
  }
  // Ready to bind and run again (for many rows through one statement).
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }

  std::string text(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::string blob(int i) const {
    const char* b = static_cast<const char*>(sqlite3_column_blob(s_, i));
    return b ? std::string(b, static_cast<std::size_t>(sqlite3_column_bytes(s_, i))) : std::string();
  }
  std::int64_t int64(int i) const { return sqlite3_column_int64(s_, i); }
  double real(int i) const { return sqlite3_column_double(s_, i); }
  bool is_null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace pendular::server::sql
