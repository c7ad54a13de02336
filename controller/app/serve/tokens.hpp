// API tokens of `hestia serve`: who may call the HTTP API, and as what role.
//
// Where they live: a small sqlite file beside the state file,
// "<state file>.tokens", not a table of the state store. Why: the state
// store's schema (kb/src/state_schema.cpp) is the knowledge base's record
// of the house; tokens are the service's access control, which a
// `hestia state --prune` or a copy of the state to another machine should
// not carry along. (Moving them into the store is a schema v7 migration,
// left for later; see docs/serve.md.)
//
// Only a hash of each token is stored: libsodium's crypto_generichash
// (BLAKE2b-256). A token is 256 random bits, not a password, so a fast hash
// is enough and keeps every request's check cheap.
//
// Thread safety: one TokenStore may be used from any thread; calls are
// serialised by an internal mutex (the server checks a token per request).
// Errors: InputError (errors.hpp) for a bad name or role, a duplicate or an
// unknown name; kb::Error for a file that cannot be opened or written.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace hestia::controller::serve {

enum class Role { Viewer, Robot, Caretaker };

const char* role_name(Role r);
// nullopt for anything but viewer, robot, caretaker.
std::optional<Role> role_from_name(const std::string& name);

struct TokenInfo {
  std::string name;
  Role role = Role::Viewer;
  double created = 0;  // Unix seconds
};

class TokenStore {
 public:
  // The tokens file of a state file: "<state>.tokens".
  static std::filesystem::path beside(const std::filesystem::path& state_file);

  // Opens (creating it if absent) the tokens file at `path`.
  explicit TokenStore(const std::filesystem::path& path);
  ~TokenStore();
  TokenStore(const TokenStore&) = delete;
  TokenStore& operator=(const TokenStore&) = delete;

  // A new token for `name` (letters, digits, _ - ., 1..64 chars): 32 bytes
  // from randombytes_buf as 64 hex digits, returned once; only its hash is
  // kept. Throws InputError if the name is taken or malformed.
  std::string create(const std::string& name, Role role, double now);
  std::vector<TokenInfo> list();
  // Throws InputError ("unknown_token") if there is no such name.
  void revoke(const std::string& name);
  // The token's owner, or nullopt for an unknown or revoked token.
  std::optional<TokenInfo> check(const std::string& token);

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
  std::mutex mu_;
};

}  // namespace hestia::controller::serve
