// The embedded SWI-Prolog engine that holds Hestia's knowledge base.
// Questions to the rules go through the typed facade in api.hpp; this
// class is the plumbing under it and runs the goals people type.
//
// Contract
// - Engine::instance() initialises SWI-Prolog once per process (LC_NUMERIC=C,
//   SWI-Prolog's signal handling left on, so that C-stack overflows are
//   Prolog exceptions, not crashes) and loads the rule modules from
//   rules_dir(). There is one Engine per process; it is never destroyed.
// - halt/0,1 called from Prolog never exits the host: the halt is cancelled
//   and the goal that called it fails.
// - Thread safety: every member function may be called from any thread. A
//   thread that has no Prolog engine gets its own on first use (~0.3 ms),
//   kept until the thread exits; engines are not moved between threads
//   (that aborts SWI-Prolog 9.0.4), so run many short tasks on a pool of
//   long-lived threads. A Query belongs to the thread that created it:
//   iterate and destroy it there. Queries on one thread nest: while a newer
//   Query is open, an older one's next() throws Error, and destroying the
//   older one first closes the newer.
//   Prolog's own database is thread-safe; a load_facts() is atomic for
//   queries run through this API (it excludes their solution searches,
//   since SWI-Prolog 9.0.4 readers can see a transaction half done).
// - Errors: a Prolog exception becomes PrologError (its message as
//   SWI-Prolog prints it, and its error term); a facts file with errors
//   becomes FactsError listing every diagnostic; other failures (engine
//   start-up, a missing rules directory) are Error. All derive from Error.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hestia/kb/value.hpp"

namespace hestia::kb {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An exception raised by Prolog code, e.g. error(existence_error(node, x), _).
class PrologError : public Error {
 public:
  PrologError(const std::string& message, Value term) : Error(message), term_(std::move(term)) {}
  // The exception term as thrown.
  const Value& term() const { return term_; }
  // For error(Formal, Context): the name of Formal (existence_error, ...),
  // else the name of the thrown term.
  std::string formal_name() const;
  // For error(Formal, _): Formal itself; else the thrown term.
  const Value& formal() const;

 private:
  Value term_;
};

struct Diagnostic {
  // A note says what was done and needs no fix (a task script in a facts
  // folder, skipped); it never fails a check.
  enum class Severity { Error, Warning, Note };
  std::string file;
  int line = 0;    // 1-based; 0 when the problem is the file as a whole
  int column = 0;  // 1-based, in characters
  Severity severity = Severity::Error;
  std::string code;  // short name of the check, e.g. syntax, unknown_node
  std::string message;

  // file:line:col: error|warning|note: message [code]; just file: when
  // line is 0 (the problem is the file as a whole).
  std::string to_string() const;
  // "error", "warning" or "note".
  static const char* severity_name(Severity s);
  // From the Prolog term diagnostic(File, Line, Col, Severity, Code,
  // Message) that the rule modules give (facts, task scripts, house tests);
  // a term of another shape throws (kb::Error or std::out_of_range).
  static Diagnostic from_term(const Value& term);
};

class FactsError : public Error {
 public:
  explicit FactsError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// Values bound to the named variables of a goal before it runs. Binding
// through this, rather than pasting text into the goal, keeps user input
// from being read as Prolog.
using Bindings = std::vector<std::pair<std::string, Value>>;

// One answer: the goal's named variables (not those starting with `_`), in
// order of first appearance, with their values.
class Solution {
 public:
  const Value& operator[](std::string_view name) const;  // throws Error if absent
  const std::vector<std::pair<std::string, Value>>& bindings() const { return bindings_; }
  template <typename T>
  T get(std::string_view name) const;
  // True when the goal left no choice point: no other solution can come,
  // known without looking for one (as swipl's toplevel knows it, and says
  // `.` instead of waiting for `;`). False promises nothing: the next
  // next() may still find no solution.
  bool last() const { return last_; }

 private:
  friend class Query;
  std::vector<std::pair<std::string, Value>> bindings_;
  bool last_ = false;
};

template <>
inline std::int64_t Solution::get<std::int64_t>(std::string_view n) const { return (*this)[n].as_int(); }
template <>
inline double Solution::get<double>(std::string_view n) const { return (*this)[n].as_double(); }
template <>
inline std::string Solution::get<std::string>(std::string_view n) const { return (*this)[n].text(); }
template <>
inline std::vector<std::string> Solution::get<std::vector<std::string>>(std::string_view n) const {
  return (*this)[n].as_atoms();
}
template <>
inline Value Solution::get<Value>(std::string_view n) const { return (*this)[n]; }

// Limits for a goal from an untrusted source (the console, `hestia query`).
struct QueryLimits {
  double seconds = 0.0;         // wall time for the whole query; 0: none
  std::int64_t inferences = 0;  // 0: none
  bool sandboxed = false;       // refuse goals with side effects (library(sandbox))
};

// An open query. Move-only; solutions come one at a time from next().
class Query {
 public:
  Query(Query&&) noexcept;
  Query& operator=(Query&&) = delete;
  Query(const Query&) = delete;
  ~Query();

  // The next solution, or nullopt when there are no more. Throws PrologError
  // if the goal raises; the query is then finished.
  std::optional<Solution> next();

  class iterator {
   public:
    using value_type = Solution;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    explicit iterator(Query* q) : q_(q) { ++*this; }
    const Solution& operator*() const { return *cur_; }
    const Solution* operator->() const { return &*cur_; }
    iterator& operator++() {
      cur_ = q_->next();
      if (!cur_) q_ = nullptr;
      return *this;
    }
    bool operator==(const iterator& o) const { return q_ == o.q_; }

   private:
    Query* q_ = nullptr;
    std::optional<Solution> cur_;
  };
  iterator begin() { return iterator(this); }
  iterator end() { return iterator(); }

 private:
  friend class Engine;
  struct Impl;
  explicit Query(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

class Engine {
 public:
  // The process's engine, started on first use. Throws Error if SWI-Prolog
  // cannot start or the rule modules cannot be loaded.
  static Engine& instance();

  // Where the rule modules (hestia.pl and the modules it loads) are read
  // from: $HESTIA_RULES_DIR if set, else resources().rules (resources.hpp:
  // installed beside the binary, or the build tree's source folder).
  static std::filesystem::path rules_dir();
  // A saved state (qsave_program/2) of the engine with every rule module
  // loaded, made at build time: starting from it skips compiling the rules
  // and library(sandbox) (about 150 ms of start-up, docs/benchmarks.md). It
  // is used only if it is newer than every .pl in rules_dir(), so an edited
  // rule always wins. $HESTIA_RULES_STATE names it (empty: none); setting
  // $HESTIA_RULES_DIR alone disables it; else resources().rules_state (the
  // installed one, or the build's own).
  static std::filesystem::path rules_state();
  // Write that saved state (what the build does through hestia-rules-state).
  // Throws Error if SWI-Prolog cannot write it.
  void save_rules_state(const std::filesystem::path& file);
  // The bundled facts folder: $HESTIA_FACTS_DIR if set, else
  // resources().facts.
  static std::filesystem::path facts_dir();
  // The default house: thesis_house.pl in facts_dir().
  static std::filesystem::path default_house();

  // Files named by the paths: a file as is; a folder gives its *.pl files in
  // name order. A file named twice (again, through its folder, a symlink
  // or another relative path) is listed once, as first named. Throws Error
  // naming a path that does not exist.
  static std::vector<std::filesystem::path> expand_facts_paths(
      const std::vector<std::filesystem::path>& paths);

  // Consult a Prolog source file (a rule module, or a test file).
  void consult(const std::filesystem::path& file);

  // Read, check and load caretaker facts files, replacing the house facts
  // atomically. Returns the warnings. Throws FactsError with every
  // diagnostic when any file has an error; the facts in force are then
  // unchanged. Nothing in a facts file is executed.
  std::vector<Diagnostic> load_facts(const std::vector<std::filesystem::path>& files);
  // As load_facts(), but changes nothing; returns errors and warnings.
  std::vector<Diagnostic> check_facts(const std::vector<std::filesystem::path>& files);

  // Add a clause (Prolog text, e.g. "fact(a, 1)") at the end of its
  // predicate, in module `module`, after binding `bindings`. For scratch
  // modules and tests: the rules' own state changes through api.hpp.
  void assertz(std::string_view clause, const Bindings& bindings = {},
               std::string_view module = "user");
  // Remove the first clause that unifies; false if none did.
  bool retract(std::string_view clause, const Bindings& bindings = {},
               std::string_view module = "user");

  // Run a goal (Prolog text, module user, where the rule modules' exports
  // are visible). Throws PrologError on a syntax error in the goal.
  Query query(std::string_view goal, const Bindings& bindings = {});
  // As query(), under limits: exceeding one raises PrologError with formal
  // time_limit_exceeded or resource_error(inferences); an unsafe goal
  // under `sandboxed` raises permission_error before anything runs.
  Query query(std::string_view goal, const Bindings& bindings, const QueryLimits& limits);
  // The first solution, or nullopt if the goal fails.
  std::optional<Solution> first(std::string_view goal, const Bindings& bindings = {});
  // True if the goal succeeds.
  bool holds(std::string_view goal, const Bindings& bindings = {});

  // Interrupting a goal from another thread (the console's Ctrl-C): the
  // thread that runs goals gives its thread_id() to the one that waits for
  // the key; interrupt() then makes the Prolog work of the goal thread throw
  // PrologError with the term `interrupted` (formal_name() "interrupted"),
  // in whatever next() it is running. A goal run under QueryLimits is
  // stopped as on a time limit: it runs in a worker thread that is aborted,
  // so no catch/3 in the goal can swallow the interrupt.
  // The calling thread's Prolog thread id (it gets an engine if it has none).
  int thread_id();
  // Throws Error if there is no such thread (it has ended). An interrupt
  // sent while the thread runs no goal waits for its next call into Prolog.
  void interrupt(int thread);
  // Takes an interrupt() that reached the calling thread after its goal had
  // ended, so that it cannot hit the next one; true if there was one.
  bool take_interrupt();

 private:
  Engine();
};

}  // namespace hestia::kb
