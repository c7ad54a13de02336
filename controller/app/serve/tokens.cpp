#include "tokens.hpp"

#include <sodium.h>
#include <sqlite3.h>

#include <array>
#include <cstdio>

#include "errors.hpp"

namespace hestia::controller::serve {
namespace {

std::string hex(const unsigned char* p, std::size_t n) {
  std::string s(n * 2, '0');
  sodium_bin2hex(s.data(), s.size() + 1, p, n);
  return s;
}

std::string token_hash(const std::string& token) {
  std::array<unsigned char, crypto_generichash_BYTES> h{};
  crypto_generichash(h.data(), h.size(), reinterpret_cast<const unsigned char*>(token.data()), token.size(),
                     nullptr, 0);
  return hex(h.data(), h.size());
}

// One prepared statement, finalised on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::filesystem::path& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) fail("reading");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail("writing");
    return false;
  }
  std::string col_text(int i) { return reinterpret_cast<const char*>(sqlite3_column_text(s_, i)); }
  double col_real(int i) { return sqlite3_column_double(s_, i); }

 private:
  [[noreturn]] void fail(const char* doing) {
    throw kb::Error("tokens file " + file_.string() + ": " + doing + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* s_ = nullptr;
};

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 64) return false;
  for (const char ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-' && ch != '.') return false;
  return true;
}

}  // namespace

const char* role_name(Role r) {
  switch (r) {
    case Role::Viewer: return "viewer";
    case Role::Robot: return "robot";
    case Role::Caretaker: return "caretaker";
  }
  return "viewer";
}

std::optional<Role> role_from_name(const std::string& name) {
  for (const Role r : {Role::Viewer, Role::Robot, Role::Caretaker})
    if (name == role_name(r)) return r;
  return std::nullopt;
}

std::filesystem::path TokenStore::beside(const std::filesystem::path& state_file) {
  return std::filesystem::path(state_file.string() + ".tokens");
}

TokenStore::TokenStore(const std::filesystem::path& path) : path_(path) {
  if (sodium_init() < 0) throw kb::Error("libsodium cannot start (sodium_init failed)");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw kb::Error("cannot open the tokens file " + path.string() + ": " + why);
  }
  sqlite3_busy_timeout(db_, 2000);
  char* msg = nullptr;
  if (sqlite3_exec(db_,
                   "CREATE TABLE IF NOT EXISTS token (name TEXT PRIMARY KEY, role TEXT NOT NULL, "
                   "hash TEXT NOT NULL UNIQUE, created REAL NOT NULL)",
                   nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string why = msg ? msg : "unknown error";
    sqlite3_free(msg);
    sqlite3_close(db_);
    throw kb::Error("cannot set up the tokens file " + path.string() + ": " + why);
  }
}

TokenStore::~TokenStore() { sqlite3_close(db_); }

std::string TokenStore::create(const std::string& name, Role role, double now) {
  if (!valid_name(name))
    throw InputError("bad_token_name", "token name '" + name + "' is not 1 to 64 letters, digits, _ - or .",
                     "name the token after who holds it, e.g. tablet or robot_base", {{"name", name}}, 400);
  std::lock_guard lock(mu_);
  {
    Stmt q(db_, "SELECT name FROM token WHERE name = ?1", path_);
    if (q.text(1, name).step())
      throw InputError("token_exists", "a token named '" + name + "' exists already",
                       "revoke it first (hestia token revoke " + name + ") or choose another name",
                       {{"name", name}}, 409);
  }
  std::array<unsigned char, 32> bits{};
  randombytes_buf(bits.data(), bits.size());
  const std::string token = hex(bits.data(), bits.size());
  Stmt ins(db_, "INSERT INTO token (name, role, hash, created) VALUES (?1, ?2, ?3, ?4)", path_);
  ins.text(1, name).text(2, role_name(role)).text(3, token_hash(token)).real(4, now).step();
  return token;
}

std::vector<TokenInfo> TokenStore::list() {
  std::lock_guard lock(mu_);
  std::vector<TokenInfo> out;
  Stmt q(db_, "SELECT name, role, created FROM token ORDER BY name", path_);
  while (q.step()) out.push_back({q.col_text(0), role_from_name(q.col_text(1)).value_or(Role::Viewer), q.col_real(2)});
  return out;
}

void TokenStore::revoke(const std::string& name) {
  std::lock_guard lock(mu_);
  Stmt del(db_, "DELETE FROM token WHERE name = ?1", path_);
  del.text(1, name).step();
  if (sqlite3_changes(db_) == 0)
    throw InputError("unknown_token", "no token is named '" + name + "'", "`hestia token list` names them",
                     {{"name", name}}, 404);
}

std::optional<TokenInfo> TokenStore::check(const std::string& token) {
  std::lock_guard lock(mu_);
  Stmt q(db_, "SELECT name, role, created FROM token WHERE hash = ?1", path_);
  if (!q.text(1, token_hash(token)).step()) return std::nullopt;
  const auto role = role_from_name(q.col_text(1));
  if (!role) return std::nullopt;  // a role this version does not know grants nothing
  return TokenInfo{q.col_text(0), *role, q.col_real(2)};
}

}  // namespace hestia::controller::serve
