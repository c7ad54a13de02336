#include "hestia/kb/engine.hpp"

#include <SWI-Prolog.h>

#include <algorithm>
#include <clocale>
#include <cstdlib>
#include <mutex>
#include <shared_mutex>
#include <set>
#include <vector>
#include <sstream>

#include "foreign.hpp"
#include "utf8.hpp"
#include "hestia/kb/resources.hpp"

namespace hestia::kb {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxDepth = 10000;  // deeper terms are refused, not recursed into
// An answer is copied into C++ memory: a bound on its size keeps a goal
// such as length(L, 100000000) from exhausting the host.
constexpr std::size_t kMaxCells = 2'000'000;

// --- engines for threads that have none -----------------------------------
//
// A thread that calls in without a Prolog engine gets one of its own, kept
// for the thread's life and destroyed when it exits: reusing one engine on
// another OS thread aborts SWI-Prolog 9.0.4 (pl-thread.c stack_avail: the
// engine keeps the C-stack base of the thread that created it; measured by
// tests/kb/engine_test.cpp). Attaching costs ~0.3 ms, once per thread, so
// callers with many short tasks should use a pool of long-lived threads.

struct ThreadEngine {
  bool attached = false;
  ~ThreadEngine() {
    if (attached) PL_thread_destroy_engine();
  }
};

class EngineLease {
 public:
  EngineLease() {
    if (PL_thread_self() > 0) return;
    thread_local ThreadEngine engine;
    if (PL_thread_attach_engine(nullptr) < 0) throw Error("cannot create a Prolog engine for this thread");
    engine.attached = true;
  }
  EngineLease(const EngineLease&) = delete;
  EngineLease& operator=(const EngineLease&) = delete;
};

// --- term conversion -------------------------------------------------------

std::string get_text(term_t t, unsigned flags) {
  char* s = nullptr;
  size_t len = 0;
  std::string out;
  // BUF_STACK, then copy: BUF_MALLOC + PL_free double-freed on 9.0.4. The
  // mark/release pair frees the buffer, else a long-running host dies of
  // "Too many stacked strings" after ~10^6 calls.
  PL_STRINGS_MARK();
  if (PL_get_nchars(t, &len, &s, flags | REP_UTF8 | BUF_STACK)) out.assign(s, len);
  PL_STRINGS_RELEASE();
  return out;
}

// UTF-8, whatever the atom's internal encoding (PL_atom_nchars gives
// Latin-1 bytes, or nothing for wide atoms).
std::string atom_name(atom_t a) {
  size_t len = 0;
  char* s = nullptr;
  std::string out;
  PL_STRINGS_MARK();
  if (PL_atom_mbchars(a, &len, &s, REP_UTF8 | CVT_EXCEPTION)) out.assign(s, len);
  PL_STRINGS_RELEASE();
  return out;
}

// A scalar (anything but a list cell or compound) as a Value.
Value scalar_value(term_t t) {
  switch (PL_term_type(t)) {
    case PL_VARIABLE: return Value();
    case PL_INTEGER: {
      int64_t v = 0;
      if (PL_get_int64(t, &v)) return Value::integer(v);
      return Value::big_integer(get_text(t, CVT_INTEGER));
    }
    case PL_RATIONAL: return Value::big_integer(get_text(t, CVT_WRITE));
    case PL_FLOAT: {
      double d = 0;
      if (!PL_get_float(t, &d)) throw Error("cannot read a float");
      return Value::real(d);
    }
    case PL_ATOM: {
      atom_t a = 0;
      if (!PL_get_atom(t, &a)) throw Error("cannot read an atom");
      return Value::atom(atom_name(a));
    }
    case PL_STRING: return Value::string(get_text(t, CVT_STRING));
    case PL_NIL: return Value::list({});
    default: return Value::atom(get_text(t, CVT_WRITEQ));
  }
}

// Copies a term out with an explicit stack, not recursion: a deep answer
// must not overflow the C stack (it did, at ~4 000 levels, in the
// sanitizer build, whose frames are large).
Value to_value(term_t root) {
  if (!PL_is_acyclic(root)) throw Error("the answer is a cyclic term (such as X = f(X)), which cannot be copied out");
  struct Frame {
    term_t first;      // the children, first of n consecutive term refs
    std::size_t n;     // how many children
    atom_t name;       // 0: a list of n elements; else a compound's name
    term_t tail;       // for a list: its tail if not [] (a partial list), else 0
    std::size_t next;  // children pushed so far
  };
  std::vector<Frame> stack;
  std::vector<Value> done;  // finished values, children before their parent
  std::size_t cells = 0;
  auto count = [&] {
    if (++cells > kMaxCells)
      throw Error("answer term larger than " + std::to_string(kMaxCells) + " cells; ask for less");
  };
  auto open = [&](term_t t) {
    count();
    const int type = PL_term_type(t);
    if (type == PL_LIST_PAIR) {
      std::vector<term_t> items;
      term_t head = PL_new_term_ref(), tail = PL_copy_term_ref(t);
      while (PL_get_list(tail, head, tail)) {
        count();
        items.push_back(PL_copy_term_ref(head));
      }
      term_t refs = PL_new_term_refs(static_cast<int>(items.size()));
      for (std::size_t i = 0; i < items.size(); ++i)
        if (!PL_put_term(refs + static_cast<int>(i), items[i])) throw Error("cannot read a list");
      stack.push_back({refs, items.size(), 0, PL_get_nil(tail) ? 0 : tail, 0});
    } else if (type == PL_DICT) {
      // A dict's functor is a reserved symbol, not a text atom (reading
      // its name raised type_error(atom, dict) and left the exception
      // pending): it comes out as a string of its written form.
      done.push_back(Value::string(get_text(t, CVT_WRITEQ)));
    } else if (type == PL_TERM) {
      atom_t name = 0;
      size_t arity = 0;
      if (!PL_get_name_arity(t, &name, &arity)) {
        done.push_back(Value::atom(get_text(t, CVT_WRITEQ)));
        return;
      }
      term_t refs = PL_new_term_refs(static_cast<int>(arity));
      for (size_t i = 0; i < arity; ++i)
        if (!PL_get_arg(i + 1, t, refs + static_cast<int>(i))) throw Error("cannot read a compound");
      stack.push_back({refs, arity, name, 0, 0});
    } else {
      done.push_back(scalar_value(t));
    }
    if (stack.size() > static_cast<std::size_t>(kMaxDepth))
      throw Error("answer term nested deeper than " + std::to_string(kMaxDepth));
  };
  fid_t fid = PL_open_foreign_frame();
  try {
    open(root);
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < f.n) {
        const term_t child = f.first + static_cast<int>(f.next++);
        open(child);  // may grow the stack: f is not used after this
        continue;
      }
      if (f.tail && f.next == f.n) {  // a partial list's tail, converted last
        f.next++;
        open(f.tail);
        continue;
      }
      Frame g = f;
      stack.pop_back();
      if (g.name) {
        std::vector<Value> args(std::make_move_iterator(done.end() - static_cast<std::ptrdiff_t>(g.n)),
                                std::make_move_iterator(done.end()));
        done.resize(done.size() - g.n);
        done.push_back(Value::compound(atom_name(g.name), std::move(args)));
      } else {
        // A partial list is kept as '[|]'(H, T) so that nothing is lost.
        std::optional<Value> rest;
        if (g.tail) {
          rest = std::move(done.back());
          done.pop_back();
        }
        std::vector<Value> items(std::make_move_iterator(done.end() - static_cast<std::ptrdiff_t>(g.n)),
                                 std::make_move_iterator(done.end()));
        done.resize(done.size() - g.n);
        if (!rest) {
          done.push_back(Value::list(std::move(items)));
        } else {
          for (auto it = items.rbegin(); it != items.rend(); ++it)
            rest = Value::compound("[|]", {std::move(*it), std::move(*rest)});
          done.push_back(std::move(*rest));
        }
      }
    }
  } catch (...) {
    PL_close_foreign_frame(fid);
    throw;
  }
  PL_close_foreign_frame(fid);
  return std::move(done.back());
}

bool put_value(term_t t, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Variable: return PL_put_variable(t);
    case Value::Kind::Integer: return PL_put_int64(t, v.as_int());
    case Value::Kind::BigInteger: {
      // Digits only: anything else would be read as Prolog text.
      const std::string& d = v.text();
      const std::size_t start = !d.empty() && d[0] == '-' ? 1 : 0;
      if (d.size() == start || d.find_first_not_of("0123456789", start) != std::string::npos)
        throw Error("big integer binding '" + d + "' is not a decimal integer");
      return PL_chars_to_term(d.c_str(), t);
    }
    case Value::Kind::Float: return PL_put_float(t, v.as_double());
    case Value::Kind::Atom: {
      const std::string& s = v.as_atom();
      return PL_unify_chars(t, PL_ATOM | REP_UTF8, s.size(), s.c_str());
    }
    case Value::Kind::String: {
      const std::string& s = v.as_string();
      return PL_unify_chars(t, PL_STRING | REP_UTF8, s.size(), s.c_str());
    }
    case Value::Kind::List: {
      if (!PL_put_nil(t)) return false;
      const auto& items = v.as_list();
      term_t h = PL_new_term_ref();
      for (auto it = items.rbegin(); it != items.rend(); ++it)
        if (!PL_put_variable(h) || !put_value(h, *it) || !PL_cons_list(t, h, t)) return false;
      return true;
    }
    case Value::Kind::Compound: {
      const auto& args = v.args();
      term_t a = PL_new_term_refs(static_cast<int>(args.size()));
      for (size_t i = 0; i < args.size(); ++i)
        if (!put_value(a + static_cast<int>(i), args[i])) return false;
      atom_t name = PL_new_atom_mbchars(REP_UTF8, v.functor().size(), v.functor().c_str());
      functor_t f = PL_new_functor_sz(name, args.size());
      PL_unregister_atom(name);
      return PL_cons_functor_v(t, f, a);
    }
  }
  return false;
}

// --- exceptions ------------------------------------------------------------

module_t user_module() { return PL_new_module(PL_new_atom("user")); }

// The engine calls only exports of the facade module api (kb/prolog/api.pl),
// except while it starts: host.pl is consulted first and loads the rules
// through host:load_rules/1, and an exception raised then must still be
// worded, so message_text/2 is called in host too (api re-exports both:
// it is the same predicate).
constexpr const char* kApi = "api";
constexpr const char* kBoot = "host";

std::string message_of(term_t ex) {
  fid_t f = PL_open_foreign_frame();
  term_t a = PL_new_term_refs(2);
  std::string text;
  predicate_t p = PL_predicate("message_text", 2, kBoot);
  if (PL_put_term(a, ex) && PL_call_predicate(nullptr, PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p, a))
    text = get_text(a + 1, CVT_STRING | CVT_ATOM);
  PL_clear_exception();
  PL_discard_foreign_frame(f);
  return text.empty() ? "Prolog exception" : text;
}

// Turn a pending exception (recorded, so it survives closing its query)
// into a PrologError.
[[noreturn]] void throw_recorded(record_t rec) {
  term_t ex = PL_new_term_ref();
  PL_recorded(rec, ex);
  PL_erase(rec);
  Value v = to_value(ex);
  std::string msg = message_of(ex);
  throw PrologError(msg, std::move(v));
}

// Call pred(args...) once in module user. Throws on exception.
bool call_once(const char* name, int arity, const char* module, term_t args) {
  predicate_t p = PL_predicate(name, arity, module);
  qid_t q = PL_open_query(user_module(), PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION, p, args);
  if (!q) throw Error("cannot open a Prolog query");
  int rc = PL_next_solution(q);
  record_t rec = nullptr;
  if (!rc) {
    if (term_t ex = PL_exception(q)) rec = PL_record(ex);
  }
  PL_cut_query(q);
  if (rec) throw_recorded(rec);
  return rc != 0;
}

// The characters of UTF-8 `text` before byte `offset` (the reader's
// positions count characters): its bytes that do not continue one.
std::int64_t chars_before(std::string_view text, std::size_t offset) {
  std::int64_t chars = 0;
  for (std::size_t k = 0; k < offset && k < text.size(); ++k)
    chars += (static_cast<unsigned char>(text[k]) & 0xC0) != 0x80;
  return chars;
}

// Parse Prolog text into `term`, binding named variables from `bindings`.
// Returns the named variables, in order.
std::vector<std::pair<std::string, term_t>> parse(std::string_view text, const Bindings& bindings,
                                                  term_t term) {
  // SWI-Prolog 9.0.4's reader reads freed memory on some malformed UTF-8
  // (AddressSanitizer, heap-use-after-free under strtol inside
  // read_term; fuzz finding 14): such text never reaches it. Its position
  // is a character's, as for every other syntax error (the text before
  // the bad byte is UTF-8); the message names the byte too.
  if (const auto bad = utf8::first_invalid(text))
    throw PrologError("the text is not valid UTF-8 at byte " + std::to_string(*bad + 1) + " (after " +
                          std::to_string(chars_before(text, *bad)) +
                          " characters); type it again, or save the file it came from as UTF-8",
                      Value::compound("error", {Value::compound("syntax_error", {Value::atom("not_utf8")}),
                                                Value::compound("string", {Value::string(std::string()),
                                                                           Value::integer(chars_before(text, *bad))})}));
  // Nor a number written with a quote (0'c, 16'ff): the same reader reads
  // freed memory when one straddles its 512-byte buffer's end (findings
  // 19 and 21).
  if (const auto q = first_quoted_number(text)) {
    throw PrologError(q->message,
                      Value::compound("error", {Value::compound("syntax_error", {Value::atom(q->code)}),
                                                Value::compound("string", {Value::string(std::string(text)),
                                                                           Value::integer(chars_before(text, q->offset))})}));
  }
  term_t a = PL_new_term_refs(3);
  if (!PL_unify_chars(a, PL_STRING | REP_UTF8, text.size(), text.data()))
    throw Error("cannot pass goal text to Prolog");
  if (!call_once("parse_goal", 3, kApi, a) || !PL_put_term(term, a + 1))
    throw Error("cannot parse goal text");
  std::vector<std::pair<std::string, term_t>> vars;
  term_t list = PL_copy_term_ref(a + 2), head = PL_new_term_ref();
  while (PL_get_list(list, head, list)) {
    term_t name = PL_new_term_ref(), var = PL_new_term_ref();
    if (!PL_get_arg(1, head, name) || !PL_get_arg(2, head, var)) throw Error("parse_goal gave a malformed binding");
    vars.emplace_back(get_text(name, CVT_ATOM), var);
  }
  for (const auto& [name, value] : bindings) {
    auto it = std::find_if(vars.begin(), vars.end(), [&n = name](auto& p) { return p.first == n; });
    if (it == vars.end()) throw Error("binding for " + name + ", which the goal does not use");
    term_t v = PL_new_term_ref();
    if (!put_value(v, value) || !PL_unify(it->second, v))
      throw Error("cannot bind " + name + " to " + value.to_prolog());
  }
  return vars;
}

term_t qualified(std::string_view module, term_t t) {
  term_t q = PL_new_term_ref();
  term_t m = PL_new_term_ref();
  if (!PL_unify_chars(m, PL_ATOM | REP_UTF8, module.size(), module.data()) ||
      !PL_cons_functor(q, PL_new_functor(PL_new_atom(":"), 2), m, t))
    throw Error("cannot build a module-qualified term");
  return q;
}

// Runs `body` inside a foreign frame that is discarded afterwards.
template <typename F>
auto in_frame(F&& body) {
  EngineLease lease;
  fid_t f = PL_open_foreign_frame();
  try {
    auto r = body();
    PL_discard_foreign_frame(f);
    return r;
  } catch (...) {
    PL_discard_foreign_frame(f);
    throw;
  }
}

// $var as a path, when set and not empty.
std::optional<fs::path> env_path(const char* var) {
  const char* v = std::getenv(var);
  if (v && *v) return fs::path(v);
  return std::nullopt;
}

Value files_value(const std::vector<fs::path>& files) {
  std::vector<Value> items;
  for (const auto& f : files) items.push_back(Value::atom(f.string()));
  return Value::list(std::move(items));
}

}  // namespace

// --- errors ----------------------------------------------------------------

const Value& PrologError::formal() const {
  if (term_.kind() == Value::Kind::Compound && term_.functor() == "error" && term_.args().size() == 2)
    return term_.args()[0];
  return term_;
}

std::string PrologError::formal_name() const {
  const Value& f = formal();
  if (f.kind() == Value::Kind::Compound || f.kind() == Value::Kind::Atom) return f.text();
  return {};
}

Diagnostic Diagnostic::from_term(const Value& d) {
  const auto& a = d.args();
  Diagnostic out;
  out.file = a.at(0).kind() == Value::Kind::Atom ? a[0].as_atom() : a[0].to_prolog();
  out.line = static_cast<int>(a.at(1).as_int());
  out.column = static_cast<int>(a.at(2).as_int());
  const std::string severity = a.at(3).as_atom();
  out.severity = severity == "error"  ? Diagnostic::Severity::Error
                 : severity == "note" ? Diagnostic::Severity::Note
                                      : Diagnostic::Severity::Warning;
  out.code = a.at(4).as_atom();
  out.message = a.at(5).text();
  return out;
}

const char* Diagnostic::severity_name(Severity s) {
  switch (s) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

std::string Diagnostic::to_string() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ':' << line << ':' << column;
  s << ": " << severity_name(severity) << ": " << message << " [" << code << ']';
  return s.str();
}

namespace {
std::string facts_error_summary(const std::vector<Diagnostic>& ds) {
  std::size_t errors = std::count_if(ds.begin(), ds.end(), [](const Diagnostic& d) {
    return d.severity == Diagnostic::Severity::Error;
  });
  std::string s = std::to_string(errors) + (errors == 1 ? " error" : " errors") + " in facts";
  for (const auto& d : ds) {
    s += '\n';
    s += d.to_string();
  }
  return s;
}
}  // namespace

FactsError::FactsError(std::vector<Diagnostic> diagnostics)
    : Error(facts_error_summary(diagnostics)), diagnostics_(std::move(diagnostics)) {}

const Value& Solution::operator[](std::string_view name) const {
  for (const auto& [n, v] : bindings_)
    if (n == name) return v;
  throw Error("no variable " + std::string(name) + " in this solution");
}

// --- queries ---------------------------------------------------------------

// Prolog queries on one thread nest: an inner one must be finished before
// its outer one moves on or closes (else SWI-Prolog 9.0.4 aborts in
// discardChoicesAfter). The open ones are kept on a per-thread stack;
// closing an outer query first closes the inner ones, which then refuse
// to go on.
thread_local std::vector<void*> open_queries;  // Query::Impl*, innermost last

// SWI-Prolog 9.0.4 readers can see a transaction half committed (measured:
// a reload of the same house made node(kitchen) fail in another thread).
// So a load_facts() excludes solution searches, which share this lock.
std::shared_mutex reload_mutex;

struct Query::Impl {
  EngineLease lease;  // first member: released last
  fid_t frame = 0;
  qid_t qid = 0;
  std::vector<std::pair<std::string, term_t>> vars;
  bool done = false;
  bool closed_by_outer = false;

  Impl() {
    frame = PL_open_foreign_frame();
    open_queries.push_back(this);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  bool innermost() const { return !open_queries.empty() && open_queries.back() == this; }

  void close() {
    if (std::find(open_queries.begin(), open_queries.end(), this) == open_queries.end()) return;
    while (!innermost()) {
      Impl* inner = static_cast<Impl*>(open_queries.back());
      inner->close();
      inner->done = inner->closed_by_outer = true;
    }
    if (qid) {
      PL_cut_query(qid);
      qid = 0;
    }
    if (frame) {
      PL_discard_foreign_frame(frame);
      frame = 0;
    }
    open_queries.pop_back();
  }
  ~Impl() { close(); }
};

Query::Query(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Query::Query(Query&&) noexcept = default;
Query::~Query() = default;

std::optional<Solution> Query::next() {
  if (impl_ && impl_->closed_by_outer)
    throw Error("this query was closed because an older query on the same thread was closed first");
  if (!impl_ || impl_->done) return std::nullopt;
  if (!impl_->innermost())
    throw Error("a newer query on this thread is still open; finish or destroy it before going on with this one");
  int rc = 0;
  {
    std::shared_lock lock(reload_mutex);
    rc = PL_next_solution(impl_->qid);
  }
  if (rc == PL_S_EXCEPTION) {
    record_t rec = PL_record(PL_exception(impl_->qid));
    impl_->done = true;
    PL_cut_query(impl_->qid);
    impl_->qid = 0;
    throw_recorded(rec);
  }
  if (rc == PL_S_FALSE) {
    impl_->done = true;
    impl_->close();
    return std::nullopt;
  }
  Solution s;
  for (const auto& [name, t] : impl_->vars)
    if (!name.starts_with('_')) s.bindings_.emplace_back(name, to_value(t));
  if (rc == PL_S_LAST) {
    s.last_ = true;
    impl_->done = true;
    impl_->close();
  }
  return s;
}

// --- engine ----------------------------------------------------------------

namespace {

// The saved state is used only when it is newer than every rule module, so
// an edited rule is never shadowed by a stale state (see rules_state()).
bool state_is_fresh(const fs::path& state, const fs::path& rules) {
  std::error_code ec;
  if (state.empty() || !fs::is_regular_file(state, ec)) return false;
  const auto built = fs::last_write_time(state, ec);
  if (ec) return false;
  for (const auto& e : fs::directory_iterator(rules, ec)) {
    if (e.path().extension() != ".pl") continue;
    const auto t = fs::last_write_time(e.path(), ec);
    if (ec || t > built) return false;
  }
  return !ec;
}

}  // namespace

Engine::Engine() {
  // Prolog reads and writes floats with '.', whatever the user's locale.
  setenv("LC_NUMERIC", "C", 1);
  std::setlocale(LC_NUMERIC, "C");
  register_graph_predicates();
  register_limit_predicates();
  register_zone_predicates();
  const fs::path main = rules_dir() / "hestia.pl";
  if (!fs::exists(main))
    throw Error("rule modules not found: " + main.string() + " does not exist; set HESTIA_RULES_DIR");
  static std::string state = rules_state().string();
  const bool from_state = state_is_fresh(state, rules_dir());
  static char arg0[] = "hestia", q[] = "--quiet", nopacks[] = "--no-packs", f[] = "-f",
              none[] = "none", tty[] = "--no-tty", x[] = "-x";
  static char* argv[] = {arg0, q, nopacks, f, none, tty, x, state.data(), nullptr};
  if (!PL_initialise(from_state ? 8 : 6, argv)) throw Error("SWI-Prolog could not start (PL_initialise failed)");
  if (from_state) {
    // qsave_program/2 saves the flag autoload=false; library predicates
    // (member/2, aggregate_all/3, ...) must autoload as they do from source.
    in_frame([&] {
      term_t a = PL_new_term_refs(2);
      if (!PL_put_atom_chars(a, "autoload") || !PL_put_atom_chars(a + 1, "true") ||
          !call_once("set_prolog_flag", 2, "system", a))
        throw Error("cannot restore the autoload flag after loading " + state);
      return 0;
    });
    return;  // the rule modules are in the state already
  }
  consult(rules_dir() / "host.pl");
  in_frame([&] {
    term_t a = PL_new_term_ref();
    const std::string path = main.string();
    if (!PL_unify_chars(a, PL_ATOM | REP_UTF8, path.size(), path.c_str()) ||
        !call_once("load_rules", 1, kBoot, a))
      throw Error("cannot load the rule modules from " + path);
    return 0;
  });
}

void Engine::save_rules_state(const fs::path& file) {
  in_frame([&] {
    // autoload(false): save what the rules loaded, nothing more, so that
    // a start from the state behaves as a start from the sources (library
    // predicates still autoload on first use, as there).
    term_t a = PL_new_term_refs(2);
    const std::string s = file.string();
    term_t opt = PL_new_term_ref();
    if (!PL_unify_chars(a, PL_ATOM | REP_UTF8, s.size(), s.c_str()) ||
        !PL_chars_to_term("[autoload(false)]", opt) || !PL_put_term(a + 1, opt) ||
        !call_once("qsave_program", 2, "user", a))
      throw Error("cannot save the rules state to " + s);
    return 0;
  });
}

Engine& Engine::instance() {
  static Engine engine;
  return engine;
}

// The fallbacks are looked up only when no override is set, so the
// overrides work for a binary that has no data files of its own.
fs::path Engine::rules_dir() {
  if (auto p = env_path("HESTIA_RULES_DIR")) return *p;
  return resources().rules;
}
fs::path Engine::rules_state() {
  if (const char* v = std::getenv("HESTIA_RULES_STATE")) return v;  // empty: never use one
  if (std::getenv("HESTIA_RULES_DIR")) return {};
  return resources().rules_state;
}
fs::path Engine::facts_dir() {
  if (auto p = env_path("HESTIA_FACTS_DIR")) return *p;
  return resources().facts;
}
fs::path Engine::default_house() { return facts_dir() / "thesis_house.pl"; }

std::vector<fs::path> Engine::expand_facts_paths(const std::vector<fs::path>& paths) {
  std::vector<fs::path> out;
  // Read twice, a file's facts would all be reported as duplicates.
  std::set<fs::path> seen;  // canonical paths: symlinks and ./ resolved
  auto add = [&](const fs::path& f) {
    std::error_code ec;
    fs::path key = fs::canonical(f, ec);
    if (ec) key = fs::absolute(f).lexically_normal();
    if (seen.insert(key).second) out.push_back(f);
  };
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && e.path().extension() == ".pl") found.push_back(e.path());
      std::sort(found.begin(), found.end());
      if (found.empty()) throw Error(p.string() + ": folder has no .pl facts files");
      for (const auto& f : found) add(f);
    } else if (fs::exists(p, ec)) {
      add(p);
    } else {
      throw Error(p.string() + ": no such file or folder; pass a facts file or a folder of .pl files");
    }
  }
  return out;
}

void Engine::consult(const fs::path& file) {
  in_frame([&] {
    term_t a = PL_new_term_ref();
    const std::string s = file.string();
    if (!PL_unify_chars(a, PL_ATOM | REP_UTF8, s.size(), s.c_str())) throw Error("bad path");
    if (!call_once("consult", 1, "system", a)) throw Error("cannot load " + s);
    return 0;
  });
}

namespace {
std::vector<Diagnostic> run_facts(const char* pred, int arity, const std::vector<fs::path>& files) {
  return in_frame([&] {
    term_t a = PL_new_term_refs(arity);
    if (!put_value(a, files_value(files))) throw Error("cannot pass file names to Prolog");
    if (!call_once(pred, arity, kApi, a)) throw Error(std::string("api:") + pred + " failed");
    std::vector<Diagnostic> out;
    const Value diags = to_value(a + arity - 1);
    for (const Value& d : diags.as_list()) out.push_back(Diagnostic::from_term(d));
    return out;
  });
}
}  // namespace

std::vector<Diagnostic> Engine::load_facts(const std::vector<fs::path>& files) {
  std::unique_lock lock(reload_mutex);
  auto ds = run_facts("load_house", 2, files);
  if (std::any_of(ds.begin(), ds.end(),
                  [](const Diagnostic& d) { return d.severity == Diagnostic::Severity::Error; }))
    throw FactsError(std::move(ds));
  return ds;
}

std::vector<Diagnostic> Engine::check_facts(const std::vector<fs::path>& files) {
  return run_facts("check_house", 3, files);
}

void Engine::assertz(std::string_view clause, const Bindings& bindings, std::string_view module) {
  in_frame([&] {
    term_t t = PL_new_term_ref();
    parse(clause, bindings, t);
    call_once("assertz", 1, "system", qualified(module, t));
    return 0;
  });
}

bool Engine::retract(std::string_view clause, const Bindings& bindings, std::string_view module) {
  return in_frame([&] {
    term_t t = PL_new_term_ref();
    parse(clause, bindings, t);
    return call_once("retract", 1, "system", qualified(module, t));
  });
}

Query Engine::query(std::string_view goal, const Bindings& bindings) {
  return query(goal, bindings, QueryLimits{});
}

Query Engine::query(std::string_view goal, const Bindings& bindings, const QueryLimits& limits) {
  auto impl = std::make_unique<Query::Impl>();
  term_t g = PL_new_term_refs(2);
  impl->vars = parse(goal, bindings, g);  // on throw, ~Impl discards the frame
  const bool limited = limits.seconds > 0 || limits.inferences > 0 || limits.sandboxed;
  if (limited) {
    const Value lim = Value::compound(
        "limits", {Value::real(limits.seconds), Value::integer(limits.inferences),
                   Value::atom(limits.sandboxed ? "true" : "false")});
    term_t user_goal = PL_new_term_ref();
    if (!PL_put_term(user_goal, g) || !PL_put_term(g, qualified("user", user_goal)) ||
        !put_value(g + 1, lim))
      throw Error("cannot build a limited query");
  }
  impl->qid = PL_open_query(user_module(), PL_Q_NODEBUG | PL_Q_CATCH_EXCEPTION | PL_Q_EXT_STATUS,
                            limited ? PL_predicate("limited_query", 2, kApi)
                                    : PL_predicate("call", 1, "system"),
                            g);
  if (!impl->qid) throw Error("cannot open a Prolog query");
  return Query(std::move(impl));
}

std::optional<Solution> Engine::first(std::string_view goal, const Bindings& bindings) {
  Query q = query(goal, bindings);
  return q.next();
}

bool Engine::holds(std::string_view goal, const Bindings& bindings) {
  return first(goal, bindings).has_value();
}

// --- interrupts --------------------------------------------------------------

int Engine::thread_id() {
  EngineLease lease;
  return PL_thread_self();
}

void Engine::interrupt(int thread) {
  in_frame([&] {
    // thread_signal(Thread, throw(interrupted)): the goal runs in the
    // target thread at its next signal check, and throws there.
    term_t a = PL_new_term_refs(2);
    term_t thrown = PL_new_term_ref();
    if (!PL_put_integer(a, thread) || !PL_put_atom_chars(thrown, "interrupted") ||
        !PL_cons_functor(a + 1, PL_new_functor(PL_new_atom("throw"), 1), thrown))
      throw Error("cannot build an interrupt");
    try {
      call_once("thread_signal", 2, "system", a);
    } catch (const PrologError& e) {
      throw Error("cannot interrupt Prolog thread " + std::to_string(thread) + ": " + e.what());
    }
    return 0;
  });
}

bool Engine::take_interrupt() {
  return in_frame([&] {
    // A pending thread_signal/2 goal runs here; the throw it makes is the
    // interrupt, and goes no further.
    const bool thrown = PL_handle_signals() < 0 || PL_exception(0);
    PL_clear_exception();
    return thrown;
  });
}

}  // namespace hestia::kb
