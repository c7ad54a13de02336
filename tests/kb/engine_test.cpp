// The embedded engine through its C++ API (issue #2): queries and bindings,
// errors, facts loading and checking, hostile facts files, door states,
// topology changes and threads. Everything runs against the real engine.
//
// The Engine is one per process and shared by every test: each test starts
// from the default house with no robot door states (EngineTest::SetUp) and
// leaves it that way (TearDown).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <set>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hestia/kb/engine.hpp"

namespace hestia::kb {

// How gtest prints a Value in a failure message (found by ADL).
static void PrintTo(const Value& v, std::ostream* os) { *os << kind_name(v.kind()) << ' ' << v.to_prolog(); }

namespace {

namespace fs = std::filesystem;
using V = std::vector<std::string>;

const fs::path kData = fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "kb";

Engine& engine() { return Engine::instance(); }

// A folder of its own for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("hestia_kb_tests." + std::to_string(::getpid()) + "." + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream out(p, std::ios::binary);
    out << text;
    return p;
  }

 private:
  fs::path path_;
};

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

Value atoms(const V& names) {
  std::vector<Value> items;
  for (const auto& n : names) items.push_back(Value::atom(n));
  return Value::list(std::move(items));
}

struct Route {
  V path, actions, directions;
  Value cost;
};

std::optional<Route> route(const std::string& from, const std::string& to,
                           Value options = Value::list({})) {
  auto s = engine().first("route(F, T, route(P, A, D, C), O)",
                          {{"F", Value::atom(from)}, {"T", Value::atom(to)}, {"O", std::move(options)}});
  if (!s) return std::nullopt;
  return Route{s->get<V>("P"), s->get<V>("A"), s->get<V>("D"), s->get<Value>("C")};
}

std::vector<Diagnostic> errors_in(const std::vector<Diagnostic>& ds) {
  std::vector<Diagnostic> out;
  for (const auto& d : ds)
    if (d.severity == Diagnostic::Severity::Error) out.push_back(d);
  return out;
}

std::vector<Diagnostic> with_code(const std::vector<Diagnostic>& ds, const std::string& code) {
  std::vector<Diagnostic> out;
  for (const auto& d : ds)
    if (d.code == code) out.push_back(d);
  return out;
}

std::int64_t limit(const std::string& key) {
  auto s = engine().first("facts:house_limits(L), get_dict(K, L, X)", {{"K", Value::atom(key)}});
  if (!s) throw std::logic_error("no house limit " + key);
  return s->get<std::int64_t>("X");
}

const V kKitchenBedroom = {"kitchen", "door_one", "interior_corridor_one", "corridor",
                           "interior_corridor_two", "interior_corridor_three", "door_four",
                           "bedroom"};
const V kKitchenBathroom = {"kitchen", "door_one", "interior_corridor_one", "door_three",
                            "bathroom"};

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override { reset(); }
  void TearDown() override { reset(); }
  static void reset() {
    engine().holds("retractall(doors:state(_,_))");
    engine().holds(
        "forall(current_predicate(hestia_test_scratch:N/A), "
        "(functor(H, N, A), retractall(hestia_test_scratch:H)))");
    EXPECT_TRUE(engine().load_facts({Engine::default_house()}).empty());
  }
  TempDir tmp;
};

// --- the default house and routes ------------------------------------------

TEST_F(EngineTest, PathsOfTheBundledFiles) {
  EXPECT_TRUE(fs::exists(Engine::rules_dir() / "hestia.pl"));
  EXPECT_EQ(Engine::default_house().filename(), "thesis_house.pl");
  EXPECT_EQ(Engine::default_house().parent_path(), Engine::facts_dir());
  EXPECT_TRUE(fs::exists(Engine::default_house()));
}

TEST_F(EngineTest, ThesisRouteKitchenToBedroom) {
  auto s = engine().first("route(kitchen, bedroom, route(P, A, D, C))");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<V>("P"), kKitchenBedroom);
  EXPECT_EQ(s->get<V>("A"), (V{"cd", "cd", "fc", "fc", "fc", "cd", "cd"}));
  EXPECT_EQ(s->get<V>("D"), (V{"east", "east", "east", "east", "east", "south", "south"}));
  EXPECT_EQ(s->get<std::int64_t>("C"), 700);  // an integer, as the thesis prints it
  EXPECT_EQ((*s)["C"].kind(), Value::Kind::Integer);
}

TEST_F(EngineTest, ReverseRouteReversesPathAndDirections) {
  auto r = route("bedroom", "kitchen");
  ASSERT_TRUE(r);
  V want = kKitchenBedroom;
  std::reverse(want.begin(), want.end());
  EXPECT_EQ(r->path, want);
  EXPECT_EQ(r->directions, (V{"north", "north", "west", "west", "west", "west", "west"}));
  EXPECT_EQ(r->cost.as_int(), 700);
}

TEST_F(EngineTest, RouteWithBindingsAndToItself) {
  auto r = route("kitchen", "bathroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, kKitchenBathroom);
  EXPECT_EQ(r->cost.as_int(), 400);
  auto self = route("kitchen", "kitchen");
  ASSERT_TRUE(self);
  EXPECT_EQ(self->path, (V{"kitchen"}));
  EXPECT_TRUE(self->actions.empty());
  EXPECT_EQ(self->cost.as_int(), 0);
}

// --- bindings ----------------------------------------------------------------

TEST_F(EngineTest, BoundUserTextIsAnAtomNotCode) {
  const std::string hostile = "kitchen), assertz(hestia_test_scratch:injected), (x";
  try {
    engine().first("route(F, bedroom, R)", {{"F", Value::atom(hostile)}});
    FAIL() << "expected an existence error";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "existence_error");
    ASSERT_EQ(e.formal().kind(), Value::Kind::Compound);
    ASSERT_EQ(e.formal().args().size(), 2U);
    EXPECT_EQ(e.formal().args()[0], Value::atom("node"));
    EXPECT_EQ(e.formal().args()[1], Value::atom(hostile));  // the whole text, one atom
  }
  EXPECT_FALSE(engine().holds("catch(hestia_test_scratch:injected, _, fail)"));

  // The brief's example: it is just an unknown node.
  try {
    engine().first("route(F, bedroom, R)", {{"F", Value::atom("kitchen), halt, (x")}});
    FAIL() << "expected an existence error";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "existence_error");
  }
  // Text that looks like a variable or a quoted atom stays text.
  EXPECT_TRUE(engine().holds("A == 'X'", {{"A", Value::atom("X")}}));
  EXPECT_TRUE(engine().holds("atom_length(A, 5)", {{"A", Value::atom("'a' b")}}));
  EXPECT_TRUE(engine().holds("string(S), string_length(S, 7)", {{"S", Value::string("halt. %")}}));
  // And the engine still answers.
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

TEST_F(EngineTest, BindingAVariableTheGoalDoesNotUseIsAnError) {
  try {
    engine().first("X = 1", {{"Y", Value::integer(2)}});
    FAIL() << "expected Error";
  } catch (const PrologError&) {
    FAIL() << "not a Prolog exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find('Y'), std::string::npos) << e.what();
  }
}

TEST_F(EngineTest, BindingsOfAllKinds) {
  auto s = engine().first(
      "I2 is I * 2, F2 is F * 2, atom_length(A, AL), string_length(S, SL), length(L, LL), "
      "C = f(X, _), B2 is B + 1",
      {{"I", Value::integer(21)},
       {"F", Value::real(1.25)},
       {"A", Value::atom("ünï")},
       {"S", Value::string("üb")},
       {"L", Value::list({Value::atom("a"), Value::integer(1), Value::list({})})},
       {"C", Value::compound("f", {Value::atom("x"), Value()})},
       {"B", Value::big_integer("123456789012345678901234567890")}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<std::int64_t>("I2"), 42);
  EXPECT_EQ(s->get<double>("F2"), 2.5);
  EXPECT_EQ(s->get<std::int64_t>("AL"), 3);  // characters, not bytes
  EXPECT_EQ(s->get<std::int64_t>("SL"), 2);
  EXPECT_EQ(s->get<std::int64_t>("LL"), 3);
  EXPECT_EQ(s->get<std::string>("X"), "x");
  EXPECT_EQ((*s)["B2"].kind(), Value::Kind::BigInteger);
  EXPECT_EQ((*s)["B2"].text(), "123456789012345678901234567891");
}

// kb bug: a BigInteger is bound with PL_chars_to_term, so its text is read
// as Prolog: Value::big_integer("foo(X)") binds a compound term, not an
// integer (and not an error).
TEST_F(EngineTest, BigIntegerBindingIsNotReadAsProlog) {
  for (const char* text : {"foo(Bar)", "halt", "1 + 1", "\"str\""}) {
    SCOPED_TRACE(text);
    bool is_integer = false;
    try {
      is_integer = engine().holds("integer(X)", {{"X", Value::big_integer(text)}});
    } catch (const Error&) {
      continue;  // refusing the value is fine
    }
    EXPECT_TRUE(is_integer) << "big_integer(\"" << text << "\") was bound as a non-integer term";
  }
}

TEST_F(EngineTest, DictComesOutAsItsWrittenFormAndLeavesNoPendingException) {
  auto s = engine().first("X = f(point{x:1, y:2})");
  ASSERT_TRUE(s);
  const Value& x = (*s)["X"];
  ASSERT_EQ(x.kind(), Value::Kind::Compound);
  EXPECT_EQ(x.args().at(0), Value::string("point{x:1,y:2}"));
  // A pending exception would make this next call fail or warn.
  EXPECT_TRUE(engine().holds("true"));
}

TEST_F(EngineTest, SolutionListsNamedVariablesInOrderWithoutUnderscoreOnes) {
  auto s = engine().first("Zeta = 1, _Hidden = 2, Alpha = 3, _ = 4, Mid = Zeta");
  ASSERT_TRUE(s);
  V order;
  for (const auto& [name, value] : s->bindings()) order.push_back(name);
  EXPECT_EQ(order, (V{"Zeta", "Alpha", "Mid"}));
  EXPECT_EQ(s->get<std::int64_t>("Mid"), 1);
  EXPECT_THROW((*s)["_Hidden"], Error);
  EXPECT_THROW((*s)["Nope"], Error);
  EXPECT_THROW(s->get<std::int64_t>("Nope"), Error);
}

TEST_F(EngineTest, TypedGet) {
  auto s = engine().first(
      "I = 42, F = 2.5, A = kitchen, S = \"text\", L = [a, b, c], C = f(1), "
      "U = _, M = [a, 1]");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<std::int64_t>("I"), 42);
  EXPECT_EQ(s->get<double>("F"), 2.5);
  EXPECT_EQ(s->get<double>("I"), 42.0);  // integers convert
  EXPECT_EQ(s->get<std::string>("A"), "kitchen");
  EXPECT_EQ(s->get<std::string>("S"), "text");
  EXPECT_EQ((*s)["S"].kind(), Value::Kind::String);
  EXPECT_EQ((*s)["A"].kind(), Value::Kind::Atom);
  EXPECT_EQ(s->get<V>("L"), (V{"a", "b", "c"}));
  EXPECT_EQ(s->get<Value>("C"), Value::compound("f", {Value::integer(1)}));
  EXPECT_TRUE((*s)["U"].is_variable());
  EXPECT_THROW(s->get<std::int64_t>("A"), TypeError);
  EXPECT_THROW(s->get<std::int64_t>("F"), TypeError);
  EXPECT_THROW(s->get<double>("A"), TypeError);
  EXPECT_THROW(s->get<std::string>("I"), TypeError);
  EXPECT_THROW(s->get<V>("A"), TypeError);
  EXPECT_THROW(s->get<V>("M"), TypeError);  // 1 is not an atom
  try {
    s->get<std::int64_t>("A");
  } catch (const TypeError& e) {
    EXPECT_NE(std::string(e.what()).find("integer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("atom"), std::string::npos) << e.what();
  }
}

TEST_F(EngineTest, IntegersAtAndBeyondSixtyFourBits) {
  auto s = engine().first(
      "Max = 9223372036854775807, Over is Max + 1, Min is -Max - 1, Under is Min - 1, "
      "Big is 2 ** 100, NegBig is -(2 ** 100)");
  ASSERT_TRUE(s);
  EXPECT_EQ((*s)["Max"].kind(), Value::Kind::Integer);
  EXPECT_EQ(s->get<std::int64_t>("Max"), INT64_MAX);
  EXPECT_EQ((*s)["Min"].kind(), Value::Kind::Integer);
  EXPECT_EQ(s->get<std::int64_t>("Min"), INT64_MIN);
  EXPECT_EQ((*s)["Over"].kind(), Value::Kind::BigInteger);
  EXPECT_EQ((*s)["Over"].text(), "9223372036854775808");
  EXPECT_EQ((*s)["Under"].text(), "-9223372036854775809");
  EXPECT_EQ((*s)["Big"].text(), "1267650600228229401496703205376");
  EXPECT_EQ((*s)["NegBig"].text(), "-1267650600228229401496703205376");
  EXPECT_TRUE((*s)["Big"].is_number());
  EXPECT_THROW((*s)["Big"].as_int(), TypeError);

  // Round trip: a BigInteger bound into a goal is the same integer.
  auto r = engine().first("integer(X), Y is X - 1, Z is -X",
                          {{"X", Value::big_integer("1267650600228229401496703205376")}});
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)["Y"].text(), "1267650600228229401496703205375");
  EXPECT_EQ((*r)["Z"].text(), "-1267650600228229401496703205376");
  EXPECT_TRUE(engine().holds("X < 0, integer(X)",
                             {{"X", Value::big_integer("-1267650600228229401496703205376")}}));
}

// kb bug (engine.cpp atom_name): atoms are copied out with PL_atom_nchars(),
// which gives ISO Latin-1 text for atoms whose characters are all below 256
// ('küche' comes back as the bytes 6B FC 63 68 65, not UTF-8) and nothing at
// all for wider ones ('中文' comes back as ""). value.hpp: "Text is UTF-8".
// Strings and bound values are fine.
TEST_F(EngineTest, NonAsciiAtomsComeBackAsUtf8) {
  auto s = engine().first("X = 'küche', Y = '中文', Z = \"küche\", F = 'küche'(1)");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<std::string>("Z"), "küche");  // a string: fine
  EXPECT_EQ(s->get<std::string>("X"), "küche");
  EXPECT_EQ(s->get<std::string>("Y"), "中文");
  EXPECT_EQ((*s)["F"].functor(), "küche");
  // Going in is fine: a bound atom has the right characters.
  EXPECT_TRUE(engine().holds("atom_length(A, 5), sub_atom(A, 1, 1, _, 'ü')", {{"A", Value::atom("küche")}}));
  EXPECT_TRUE(engine().holds("atom_length(A, 2)", {{"A", Value::atom("中文")}}));
}

TEST_F(EngineTest, NonAsciiNodeNamesInARoute) {
  const fs::path f = tmp.write("utf8.pl",
                               "room('küche').\ndoor(tür).\nroom('客厅').\n"
                               "connection('küche', tür, east, 1).\nconnection(tür, '客厅', east, 1).\n"
                               "waypoint('küche', 0, 0, 0).\nwaypoint(tür, 1, 0, 0).\nwaypoint('客厅', 2, 0, 0).\n");
  ASSERT_TRUE(engine().load_facts({f}).empty());
  auto r = route("küche", "客厅");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, (V{"küche", "tür", "客厅"}));
}

// --- iteration -------------------------------------------------------------

TEST_F(EngineTest, IteratesOverEverySolution) {
  V seen;
  for (const Solution& s : engine().query("member(X, [a, b, c])")) seen.push_back(s.get<std::string>("X"));
  EXPECT_EQ(seen, (V{"a", "b", "c"}));

  Query q = engine().query("between(1, 3, N)");
  std::int64_t sum = 0;
  while (auto s = q.next()) sum += s->get<std::int64_t>("N");
  EXPECT_EQ(sum, 6);
  EXPECT_FALSE(q.next());  // stays finished
  EXPECT_FALSE(q.next());

  EXPECT_FALSE(engine().first("member(X, [])"));
  EXPECT_FALSE(engine().holds("fail"));
  EXPECT_TRUE(engine().holds("true"));
}

TEST_F(EngineTest, BreakingOutOfTheLoopStopsTheQuery) {
  int n = 0;
  for (const Solution& s : engine().query("member(X, [1, 2, 3]), assertz(hestia_test_scratch:seen(X))")) {
    EXPECT_EQ(s.get<std::int64_t>("X"), 1);
    ++n;
    break;
  }
  EXPECT_EQ(n, 1);
  // No further solution was computed after the break.
  auto all = engine().first("findall(X, hestia_test_scratch:seen(X), L)");
  ASSERT_TRUE(all);
  EXPECT_EQ(all->get<Value>("L"), Value::list({Value::integer(1)}));
  // The engine still works, including the route graph.
  EXPECT_EQ(route("kitchen", "bedroom")->cost.as_int(), 700);
}

TEST_F(EngineTest, AQueryNeverIteratedDoesNotRun) {
  {
    Query q = engine().query("assertz(hestia_test_scratch:ran)");
  }
  EXPECT_FALSE(engine().holds("catch(hestia_test_scratch:ran, _, fail)"));
}

TEST_F(EngineTest, ExceptionAfterSomeSolutions) {
  Query q = engine().query("member(X, [1, 2, 3]), (X == 2 -> throw(boom) ; true)");
  auto s = q.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<std::int64_t>("X"), 1);
  try {
    q.next();
    FAIL() << "expected the exception";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "boom");
  }
  EXPECT_FALSE(q.next());  // finished after the exception
  EXPECT_TRUE(engine().holds("true"));
}

TEST_F(EngineTest, MovedQueryCarriesOn) {
  Query a = engine().query("member(X, [1, 2, 3])");
  EXPECT_EQ(a.next()->get<std::int64_t>("X"), 1);
  Query b(std::move(a));
  EXPECT_EQ(b.next()->get<std::int64_t>("X"), 2);
  EXPECT_EQ(b.next()->get<std::int64_t>("X"), 3);
  EXPECT_FALSE(b.next());
}

TEST_F(EngineTest, NestedQueriesInsideAnIteration) {
  auto nested_sum = [] {
    std::int64_t sum = 0;
    for (const Solution& s : engine().query("member(X, [1, 2, 3])")) {
      auto inner = engine().first("Y is X * 10", {{"X", s["X"]}});
      sum += inner->get<std::int64_t>("Y");
      sum += route("kitchen", "bathroom")->cost.as_int();
    }
    return sum;
  };
  EXPECT_EQ(nested_sum(), 60 + 3 * 400);
  std::int64_t in_thread = 0;
  std::thread([&] { in_thread = nested_sum(); }).join();
  EXPECT_EQ(in_thread, 60 + 3 * 400);
}

// Queries on one thread nest (SWI-Prolog aborts otherwise): while a newer
// one is open, the older one refuses to go on; destroying the older one
// first closes the newer, which then refuses too. Nothing aborts.
TEST_F(EngineTest, TwoLiveQueriesNestOrRefuse) {
  std::optional<Query> q1(engine().query("member(X, [1, 2, 3])"));
  EXPECT_EQ(q1->next()->get<std::int64_t>("X"), 1);
  std::optional<Query> q2(engine().query("member(Y, [a, b, c])"));
  EXPECT_EQ(q2->next()->get<std::string>("Y"), "a");
  EXPECT_THROW(q1->next(), Error);  // q2 is still open
  q1.reset();                       // closes q2 first
  EXPECT_THROW(q2->next(), Error);
  q2.reset();
  EXPECT_TRUE(engine().holds("true"));
  // Properly nested use goes on working.
  Query outer = engine().query("member(X, [1, 2])");
  EXPECT_EQ(outer.next()->get<std::int64_t>("X"), 1);
  { Query inner = engine().query("member(Y, [a])"); EXPECT_TRUE(inner.next().has_value()); }
  EXPECT_EQ(outer.next()->get<std::int64_t>("X"), 2);
}

// --- errors ------------------------------------------------------------------

TEST_F(EngineTest, PrologErrorCarriesTheMessageAndTheTerm) {
  try {
    engine().first("route(kitchn, bedroom, R)");
    FAIL() << "expected an existence error";
  } catch (const PrologError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("kitchn"), std::string::npos) << what;
    EXPECT_NE(what.find("did you mean kitchen"), std::string::npos) << what;
    EXPECT_EQ(e.formal_name(), "existence_error");
    EXPECT_EQ(e.formal(), Value::compound("existence_error", {Value::atom("node"), Value::atom("kitchn")}));
    ASSERT_EQ(e.term().kind(), Value::Kind::Compound);
    EXPECT_EQ(e.term().functor(), "error");
    EXPECT_EQ(e.term().args().size(), 2U);
  }
}

TEST_F(EngineTest, SyntaxErrorInTheGoal) {
  for (const char* goal : {"X = f(", "route(kitchen,, bedroom, R)", "foo bar", "X = 'unclosed"}) {
    SCOPED_TRACE(goal);
    try {
      Query q = engine().query(goal);  // the goal is parsed here
      FAIL() << "query() did not throw";
    } catch (const PrologError& e) {
      EXPECT_EQ(e.formal_name(), "syntax_error") << e.what();
    }
    EXPECT_THROW(engine().holds(goal), PrologError);
  }
  EXPECT_TRUE(engine().holds("true"));
}

// Malformed UTF-8 never reaches SWI-Prolog's reader (whose 9.0.4 read
// freed memory on some of it: fuzz finding 14); the error names the byte,
// and its position is the character's, as for other syntax errors.
TEST_F(EngineTest, TextThatIsNotUtf8IsASyntaxErrorNamingTheByte) {
  struct Case {
    std::string goal;
    std::size_t byte, at;  // the bad byte (from 1), the characters before it
  };
  for (const Case& c : std::vector<Case>{{"X = '\xff'", 6, 5},
                                         {"member(X, [a]), X = \xc3", 21, 20},                  // a cut sequence
                                         {"X = \"\xed\xa0\x80\"", 6, 5},                      // a surrogate
                                         {"X = 'caf\xc3\xa9', Y = '\xff'", 19, 17}}) {      // after a 2-byte character
    SCOPED_TRACE(c.goal);
    try {
      Query q = engine().query(c.goal, {}, QueryLimits{1, 100000, true});
      FAIL() << "query() did not throw";
    } catch (const PrologError& e) {
      EXPECT_EQ(e.formal_name(), "syntax_error") << e.what();
      EXPECT_EQ(e.term().args()[0].args()[0].as_atom(), "not_utf8");
      EXPECT_NE(std::string(e.what()).find("not valid UTF-8 at byte " + std::to_string(c.byte) + " (after " +
                                           std::to_string(c.at) + " characters)"),
                std::string::npos)
          << e.what();
      EXPECT_EQ(e.term().args()[1].args()[1].as_int(), static_cast<std::int64_t>(c.at));
    }
  }
  EXPECT_TRUE(engine().holds("X = 'caf\xc3\xa9'"));  // well-formed UTF-8 still reads
}

// Fuzz findings 19 and 21: SWI-Prolog 9.0.4's reader reads freed memory
// when a number written with a quote (0'c, Radix'Digits) straddles its
// 512-byte buffer's end (the second and fourth goals below are such
// inputs; the release build reads them silently). None reaches it: each
// is a syntax error at its character, wherever it is.
TEST_F(EngineTest, NumbersWrittenWithAQuoteAreRefusedAtTheirPosition) {
  struct Case {
    std::string goal, syntax, words;
    std::size_t at;  // its character
  };
  const std::string pad(510, ' ');
  for (const Case& c : std::vector<Case>{{"X = 0'a", "char_code", "0'a is 97", 4},
                                         {"L" + pad + "0'", "char_code", "0'a is 97", 511},
                                         {"X = [caf\xc3\xa9, 0'\\n]", "char_code", "0'a is 97", 11},
                                         {"L" + pad + "1'", "radix_number", "in decimal", 511},
                                         {"X = 16'ff", "radix_number", "in decimal", 4}}) {
    SCOPED_TRACE(c.goal.substr(0, 40));
    try {
      Query q = engine().query(c.goal, {}, QueryLimits{1, 100000, true});
      FAIL() << "query() did not throw";
    } catch (const PrologError& e) {
      EXPECT_EQ(e.formal_name(), "syntax_error") << e.what();
      EXPECT_EQ(e.term().args()[0].args()[0].as_atom(), c.syntax);
      EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
      EXPECT_EQ(e.term().args()[1].args()[1].as_int(), static_cast<std::int64_t>(c.at));
    }
  }
  // Quoted, or inside a name, it is not a number.
  EXPECT_TRUE(engine().holds("X = 'it''s 0''k', atom_length(X, 8)"));
  EXPECT_TRUE(engine().holds("atom_codes(A, \"0'a 16'ff\"), atom_length(A, 9)"));
}

TEST_F(EngineTest, OtherBadGoals) {
  auto formal = [](const char* goal) {
    try {
      engine().holds(goal);
    } catch (const PrologError& e) {
      return e.formal_name();
    }
    return std::string("(no exception)");
  };
  EXPECT_EQ(formal("1"), "type_error");  // not callable
  EXPECT_EQ(formal("X"), "instantiation_error");
  EXPECT_EQ(formal("hestia_no_such_predicate(1)"), "existence_error");
  EXPECT_EQ(formal("route(kitchen, bedroom, R, [bogus(1)])"), "domain_error");
  EXPECT_EQ(formal("route(kitchen, bedroom, R, [closed([kitchen])])"), "existence_error");
  EXPECT_EQ(formal("set_door_state(door_one, ajar)"), "domain_error");
  EXPECT_EQ(formal("set_door_state(kitchen, open)"), "existence_error");
  EXPECT_THROW(engine().holds(""), PrologError);
}

TEST_F(EngineTest, ThrownNonErrorTerms) {
  try {
    engine().holds("throw(foo)");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "foo");
    EXPECT_EQ(e.term(), Value::atom("foo"));
    EXPECT_EQ(e.formal(), e.term());
  }
  try {
    engine().holds("throw(my_error(1, \"two\"))");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "my_error");
    EXPECT_EQ(e.term(), Value::compound("my_error", {Value::integer(1), Value::string("two")}));
  }
  try {
    engine().holds("throw(42)");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "");
    EXPECT_EQ(e.term(), Value::integer(42));
  }
}

// halt/0,1 must not exit the host (hestia.pl's at_halt + cancel_halt guard).
// Observed on SWI-Prolog 9.0.4: the goal simply fails, with no exception,
// although engine.hpp says it "fails with an error".
TEST_F(EngineTest, HaltDoesNotExitTheProcess) {
  for (const char* goal : {"halt", "halt.", "halt(0)", "halt(3)", "catch(halt, _, true)",
                           "halt, assertz(hestia_test_scratch:after_halt)"}) {
    SCOPED_TRACE(goal);
    bool succeeded = false;
    try {
      succeeded = engine().holds(goal);
    } catch (const PrologError&) {
      // an error is what the header promises; failing is what 9.0.4 does
    }
    EXPECT_FALSE(succeeded);
    // Still here, and the engine still answers.
    EXPECT_TRUE(engine().holds("true"));
  }
  EXPECT_FALSE(engine().holds("catch(hestia_test_scratch:after_halt, _, fail)"));
  // halt in another Prolog thread: that thread ends, the process does not.
  auto t = engine().first("thread_create(halt, Id), thread_join(Id, Status)");
  ASSERT_TRUE(t);
  EXPECT_NE(t->get<Value>("Status"), Value::atom("true"));
  EXPECT_EQ(route("kitchen", "bedroom")->cost.as_int(), 700);
  EXPECT_FALSE(engine().holds("hestia_halt_allowed"));
}

TEST_F(EngineTest, DeepAnswerTermIsAnErrorNotACrash) {
  const char* deep = "numlist(1, 100000, L), foldl([_, A0, f(A0)]>>true, L, a, X)";
  EXPECT_THROW(engine().first(deep), Error);
  // The same term left unreported (an underscore variable) is fine.
  EXPECT_TRUE(engine().holds("numlist(1, 100000, L), foldl([_, A0, f(A0)]>>true, L, a, _X), true"));
  // Thrown as an exception: still an Error.
  EXPECT_THROW(engine().holds("numlist(1, 100000, L), foldl([_, A0, f(A0)]>>true, L, a, X), throw(X)"),
               Error);
  // Moderately deep terms come back whole.
  auto s = engine().first("numlist(1, 5000, L), foldl([_, A0, f(A0)]>>true, L, a, X)");
  ASSERT_TRUE(s);
  const Value* v = &(*s)["X"];
  int depth = 0;
  while (v->kind() == Value::Kind::Compound) {
    v = &v->args()[0];
    ++depth;
  }
  EXPECT_EQ(depth, 5000);
  EXPECT_EQ(*v, Value::atom("a"));
  // Long lists are not deep.
  auto l = engine().first("numlist(1, 200000, L)");
  ASSERT_TRUE(l);
  EXPECT_EQ((*l)["L"].as_list().size(), 200000U);
  EXPECT_EQ((*l)["L"].as_list().back(), Value::integer(200000));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

TEST_F(EngineTest, HostileGoalTextFailsFast) {
  // Deeply nested brackets in the goal text.
  EXPECT_THROW(engine().holds("X = " + repeat("[", 30000) + repeat("]", 30000)), PrologError);
  // A huge integer, and an over-long goal, are refused before parsing.
  try {
    engine().holds("X = " + repeat("1", 5000));
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "resource_error");
    EXPECT_NE(std::string(e.what()).find("digits"), std::string::npos) << e.what();
  }
  try {
    engine().holds("X = " + repeat("a", 100000));
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "resource_error");
  }
  // A long atom bound as a value is not goal text: no cap.
  auto s = engine().first("atom_length(A, N)", {{"A", Value::atom(repeat("a", 100000))}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<std::int64_t>("N"), 100000);
  EXPECT_TRUE(engine().holds("true"));
}

// --- limited queries (QueryLimits) ---------------------------------------------

std::string limited_formal(const std::string& goal, QueryLimits limits) {
  try {
    Query q = engine().query(goal, {}, limits);
    return q.next() ? "true" : "false";
  } catch (const PrologError& e) {
    return e.formal_name();
  }
}

TEST_F(EngineTest, LimitedQueriesAnswerNormally) {
  const QueryLimits limits{2.0, 1000000, true};
  Query q = engine().query("route(kitchen, bedroom, route(P, _, _, C))", {}, limits);
  auto s = q.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->get<V>("P"), kKitchenBedroom);
  EXPECT_EQ(s->get<std::int64_t>("C"), 700);
  V all;
  for (const auto& m : engine().query("member(X, [a, b, c])", {}, limits)) all.push_back(m.get<std::string>("X"));
  EXPECT_EQ(all, (V{"a", "b", "c"}));
  auto bound = engine().query("atom_length(A, N)", {{"A", Value::atom("kitchen")}}, limits).next();
  ASSERT_TRUE(bound);
  EXPECT_EQ(bound->get<std::int64_t>("N"), 7);
}

TEST_F(EngineTest, TimeAndInferenceLimits) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(limited_formal("repeat, fail", {0.3, 0, false}), "time_limit_exceeded");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(limited_formal("repeat, fail", {0, 100000, false}), "resource_error");
  EXPECT_EQ(limited_formal("numlist(1, 1000, L), sum_list(L, _)", {0, 100000, false}), "true");
  // The caller's pause between solutions is not the goal's time...
  Query q = engine().query("member(X, [1, 2, 3])", {}, {0.3, 0, false});
  ASSERT_TRUE(q.next());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(q.next()) << "a pause before asking for the next solution used up the goal's time";
  // ...but the goal's own running time after backtracking is.
  Query slow = engine().query("member(X, [1, 2]), (X == 2 -> repeat, fail ; true)", {}, {0.3, 0, false});
  ASSERT_TRUE(slow.next());
  try {
    slow.next();
    ADD_FAILURE() << "the time limit did not cover backtracking";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "time_limit_exceeded");
  }
  EXPECT_TRUE(engine().holds("true"));
}

TEST_F(EngineTest, SandboxRefusesSideEffectsBeforeRunning) {
  const fs::path marker = tmp.path() / "sandbox_ran";
  const QueryLimits sandbox{1.0, 1000000, true};
  EXPECT_EQ(limited_formal("shell('touch " + marker.string() + "')", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("true, shell('touch " + marker.string() + "')", sandbox), "permission_error");
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_EQ(limited_formal("halt", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("open('/etc/hostname', read, _)", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("set_door_state(door_one, closed)", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("assertz(hestia_test_scratch:x)", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("load_house(['/etc/passwd'], _)", sandbox), "permission_error");
  EXPECT_EQ(engine().first("door_state(door_one, S)")->get<std::string>("S"), "open");
  // Reading is allowed.
  EXPECT_EQ(limited_formal("door_state(door_one, _)", sandbox), "true");
}

// kb bug: library(sandbox) accepts assert/retract of predicates visible in
// the module the goal runs in (DESIGN.md pitfalls), and house:room/1 and
// friends are imported into user, so a sandboxed `hestia query` goal can
// delete or add house facts.
TEST_F(EngineTest, SandboxDoesNotLetAGoalChangeTheHouse) {
  const QueryLimits sandbox{1.0, 1000000, true};
  EXPECT_EQ(limited_formal("retract(room(kitchen))", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("retractall(connection(_, _, _, _))", sandbox), "permission_error");
  EXPECT_EQ(limited_formal("assertz(room(hestia_sandbox_room))", sandbox), "permission_error");
  EXPECT_TRUE(engine().holds("node(kitchen)"));
  EXPECT_FALSE(engine().holds("catch(room(hestia_sandbox_room), _, fail)"));
  auto r = route("kitchen", "bedroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->cost.as_int(), 700);
}

// A goal that catches every exception and loops again
// (`repeat, catch((repeat, fail), _, true), fail`) once escaped both limits
// and hung the host; limited_call/2 now runs goals in a thread of their own
// and aborts it, which no catch/3 can swallow.
TEST_F(EngineTest, LimitsStopAGoalThatCatchesEverything) {
  const char* goal = "repeat, catch((repeat, fail), _, true), fail";
  EXPECT_EQ(limited_formal(goal, {1.0, 0, true}), "time_limit_exceeded");
  EXPECT_EQ(limited_formal(goal, {0, 2000000, true}), "resource_error");
}

// --- the last solution, and interrupts ----------------------------------------

// last() is what lets the console print `X = 2.` without waiting for `;`.
TEST_F(EngineTest, LastSolutionIsKnownWithoutAskingForTheNext) {
  for (const QueryLimits& limits : {QueryLimits{}, QueryLimits{2.0, 1000000, true}}) {
    Query q = engine().query("member(X, [1, 2])", {}, limits);
    auto a = q.next();
    ASSERT_TRUE(a);
    EXPECT_FALSE(a->last()) << "limits " << limits.seconds;
    auto b = q.next();
    ASSERT_TRUE(b);
    EXPECT_TRUE(b->last()) << "member/2 leaves no choice point on the last element";
    EXPECT_FALSE(q.next());
    auto det = engine().query("X = 1", {}, limits).next();
    ASSERT_TRUE(det);
    EXPECT_TRUE(det->last());
    // Not last, yet no more solutions: the next next() says so.
    Query nd = engine().query("(X = 1 ; fail)", {}, limits);
    auto c = nd.next();
    ASSERT_TRUE(c);
    EXPECT_FALSE(c->last());
    EXPECT_FALSE(nd.next());
  }
}

TEST_F(EngineTest, InterruptStopsALimitedGoalFromAnotherThread) {
  const int me = engine().thread_id();
  EXPECT_GT(me, 0);
  std::atomic<bool> started{false};
  std::thread stopper([&] {
    while (!started) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    Engine::instance().interrupt(me);
  });
  const auto t0 = std::chrono::steady_clock::now();
  started = true;
  // The goal catches everything: the interrupt still stops it (it reaches
  // the waiting caller, not the worker that runs the goal).
  Query q = engine().query("repeat, catch((repeat, fail), _, true), fail", {}, {20.0, 0, true});
  try {
    q.next();
    ADD_FAILURE() << "the goal was not interrupted";
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "interrupted");
  }
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_FALSE(engine().take_interrupt());  // nothing left over
  EXPECT_TRUE(engine().holds("true"));
}

TEST_F(EngineTest, AnInterruptAfterTheGoalEndedIsTakenNotLeftForTheNext) {
  const int me = engine().thread_id();
  // As if Ctrl-C came just after a goal ended: this thread is in C++.
  std::thread([me] { Engine::instance().interrupt(me); }).join();
  EXPECT_TRUE(engine().take_interrupt());
  EXPECT_FALSE(engine().take_interrupt());
  EXPECT_TRUE(engine().holds("true"));  // the next goal is not hit
  EXPECT_THROW(engine().interrupt(999999), Error);
}

// --- assertz / retract -------------------------------------------------------

TEST_F(EngineTest, AssertzRetractRoundTripInAScratchModule) {
  engine().assertz("fact(X, 1)", {{"X", Value::atom("a b")}}, "hestia_test_scratch");
  engine().assertz("hestia_test_scratch:fact(b, 2)");
  engine().assertz("fact(c, N)", {{"N", Value::integer(3)}}, "hestia_test_scratch");
  V order;
  for (const auto& s : engine().query("hestia_test_scratch:fact(X, _)")) order.push_back(s.get<std::string>("X"));
  EXPECT_EQ(order, (V{"a b", "b", "c"}));  // assertz appends

  EXPECT_TRUE(engine().retract("fact(X, 1)", {{"X", Value::atom("a b")}}, "hestia_test_scratch"));
  EXPECT_FALSE(engine().retract("fact(X, 1)", {{"X", Value::atom("a b")}}, "hestia_test_scratch"));
  EXPECT_FALSE(engine().retract("fact(zzz, _)", {}, "hestia_test_scratch"));
  EXPECT_TRUE(engine().retract("fact(_, 3)", {}, "hestia_test_scratch"));
  auto rest = engine().first("findall(X-N, hestia_test_scratch:fact(X, N), L)");
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->get<Value>("L"),
            Value::list({Value::compound("-", {Value::atom("b"), Value::integer(2)})}));
  // Rules can be asserted too.
  engine().assertz("double(X, Y) :- Y is 2 * X", {}, "hestia_test_scratch");
  EXPECT_EQ(engine().first("hestia_test_scratch:double(21, Y)")->get<std::int64_t>("Y"), 42);
}

TEST_F(EngineTest, AssertzErrors) {
  try {
    engine().assertz("atom(x)", {}, "hestia_test_scratch");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "permission_error");
  }
  try {
    engine().assertz("route(a, b, c)");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "permission_error");
  }
  try {
    engine().assertz("foo :- ", {}, "hestia_test_scratch");
    FAIL();
  } catch (const PrologError& e) {
    EXPECT_EQ(e.formal_name(), "syntax_error");
  }
  EXPECT_THROW(engine().retract("fact(", {}, "hestia_test_scratch"), PrologError);
}

// --- facts: loading ------------------------------------------------------------

TEST_F(EngineTest, LoadFactsIsAllOrNothing) {
  EXPECT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 200);

  const fs::path bad = tmp.write("bad.pl", "room(garden).\nroom(shed) :- true.\n");
  const auto good = Engine::expand_facts_paths({kData / "two_files"});
  std::vector<fs::path> files = good;
  files.push_back(bad);
  try {
    engine().load_facts(files);
    FAIL() << "expected FactsError";
  } catch (const FactsError& e) {
    const auto errors = errors_in(e.diagnostics());
    ASSERT_EQ(errors.size(), 1U);
    const Diagnostic& d = errors[0];
    EXPECT_EQ(d.file, bad.string());
    EXPECT_EQ(d.line, 2);
    EXPECT_EQ(d.column, 1);
    EXPECT_EQ(d.code, "rule");
    EXPECT_EQ(d.severity, Diagnostic::Severity::Error);
  }
  // The ring house is still in force; nothing of the good files or of the
  // bad file's good line was loaded.
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 200);
  EXPECT_TRUE(engine().holds("node(door_five)"));
  EXPECT_FALSE(engine().holds("node(garden)"));
  EXPECT_FALSE(engine().holds("node(hall)"));
}

TEST_F(EngineTest, FactsErrorMessageListsEveryDiagnostic) {
  const fs::path bad = tmp.write("bad.pl", "room(a).\nroom(b) :- true.\nroomm(c).\nroom(a).\n");
  try {
    engine().load_facts({bad});
    FAIL() << "expected FactsError";
  } catch (const FactsError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("2 errors in facts", 0), 0U) << what;
    EXPECT_EQ(errors_in(e.diagnostics()).size(), 2U);
    const auto dup = with_code(e.diagnostics(), "duplicate");
    ASSERT_EQ(dup.size(), 1U);
    EXPECT_EQ(dup[0].severity, Diagnostic::Severity::Warning);
    EXPECT_EQ(dup[0].line, 4);
    for (const Diagnostic& d : e.diagnostics())
      EXPECT_NE(what.find(d.to_string()), std::string::npos) << d.to_string();
  }
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

TEST(Diagnostic, ToStringFormat) {
  Diagnostic d;
  d.file = "house.pl";
  d.line = 3;
  d.column = 14;
  d.code = "unknown_node";
  d.message = "unknown node x";
  EXPECT_EQ(d.to_string(), "house.pl:3:14: error: unknown node x [unknown_node]");
  d.severity = Diagnostic::Severity::Warning;
  d.code = "duplicate";
  EXPECT_EQ(d.to_string(), "house.pl:3:14: warning: unknown node x [duplicate]");
  {
    // A note about the file as a whole: no position.
    Diagnostic note = d;
    note.line = note.column = 0;
    note.severity = Diagnostic::Severity::Note;
    note.code = "task_script";
    note.message = "a task script";
    EXPECT_EQ(note.to_string(), "house.pl: note: a task script [task_script]");
    EXPECT_STREQ(Diagnostic::severity_name(Diagnostic::Severity::Note), "note");
  }
  FactsError one({d});
  EXPECT_EQ(std::string(one.what()), "0 errors in facts\n" + d.to_string());
  d.severity = Diagnostic::Severity::Error;
  FactsError two({d});
  EXPECT_EQ(std::string(two.what()).rfind("1 error in facts", 0), 0U) << two.what();
}

TEST_F(EngineTest, WarningsDoNotStopALoad) {
  std::ifstream in(kData / "ring_house.pl");
  std::string ring((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path f = tmp.write("warn.pl", ":- dynamic room/1.\n" + ring + "room(kitchen).\n");
  const auto warnings = engine().load_facts({f});
  ASSERT_EQ(warnings.size(), 2U);
  EXPECT_EQ(warnings[0].code, "declaration");
  EXPECT_EQ(warnings[0].line, 1);
  EXPECT_EQ(warnings[1].code, "duplicate");
  for (const auto& w : warnings) EXPECT_EQ(w.severity, Diagnostic::Severity::Warning);
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 200);  // loaded
}

TEST_F(EngineTest, CheckFactsChangesNothing) {
  const auto ds = engine().check_facts({kData / "ring_house.pl"});
  EXPECT_TRUE(ds.empty());
  EXPECT_FALSE(engine().holds("node(door_five)"));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

TEST_F(EngineTest, MissingFactsFile) {
  const fs::path missing = tmp.path() / "nope.pl";
  const auto ds = engine().check_facts({missing});
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].code, "no_file");
  EXPECT_EQ(ds[0].file, missing.string());
  EXPECT_EQ(ds[0].severity, Diagnostic::Severity::Error);
  EXPECT_THROW(engine().load_facts({missing}), FactsError);
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

// A file named twice is read once: again, through its folder, by a
// symlink, or by another relative path.
TEST_F(EngineTest, ExpandFactsPathsListsAFileOnce) {
  const fs::path dir = kData / "two_files";
  const fs::path nodes = dir / "10_nodes.pl";
  EXPECT_EQ(Engine::expand_facts_paths({nodes, nodes}), std::vector<fs::path>{nodes});
  const auto with_folder = Engine::expand_facts_paths({nodes, dir});
  ASSERT_EQ(with_folder.size(), 2U);
  EXPECT_EQ(with_folder[0], nodes);
  EXPECT_EQ(with_folder[1].filename(), "20_connections.pl");
  EXPECT_EQ(Engine::expand_facts_paths({nodes, dir / "." / ".." / "two_files" / "10_nodes.pl"}).size(), 1U);
  const fs::path link = tmp.path() / "link.pl";
  fs::create_symlink(nodes, link);
  EXPECT_EQ(Engine::expand_facts_paths({link, nodes}), std::vector<fs::path>{link});
  // Read once, its facts are not duplicates of themselves.
  EXPECT_TRUE(engine().check_facts(Engine::expand_facts_paths({dir, nodes, link})).empty());
}

TEST_F(EngineTest, ExpandFactsPaths) {
  const auto files = Engine::expand_facts_paths({kData / "two_files"});
  ASSERT_EQ(files.size(), 2U);  // README.txt is not a facts file
  EXPECT_EQ(files[0].filename(), "10_nodes.pl");
  EXPECT_EQ(files[1].filename(), "20_connections.pl");
  const auto mixed = Engine::expand_facts_paths({kData / "ring_house.pl", kData / "two_files"});
  ASSERT_EQ(mixed.size(), 3U);
  EXPECT_EQ(mixed[0], kData / "ring_house.pl");
  EXPECT_THROW(Engine::expand_facts_paths({tmp.path() / "nope"}), Error);
  EXPECT_THROW(Engine::expand_facts_paths({tmp.path()}), Error);  // no .pl in it

  // A house split over two files loads as one.
  EXPECT_TRUE(engine().load_facts(files).empty());
  auto r = route("hall", "study");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, (V{"hall", "study_door", "study"}));
  EXPECT_EQ(r->cost.as_int(), 5);
  // The connections alone name undeclared nodes, reported in that file.
  const auto ds = engine().check_facts({files[1]});
  ASSERT_FALSE(ds.empty());
  for (const auto& d : ds) {
    EXPECT_EQ(d.code, "unknown_node");
    EXPECT_EQ(d.file, files[1].string());
  }
}

// --- facts: every diagnostic with its position ----------------------------------

struct Expected {
  int line, column;
  const char* code;
  Diagnostic::Severity severity;
  const char* message_part;
};

TEST_F(EngineTest, CheckFactsReportsEveryProblemWithLineAndColumn) {
  const fs::path marker = tmp.path() / "shell_ran";
  const std::string text =
      "room(kitchen).\n"                                       // 1
      "room(hall) :- true.\n"                                  // 2 rule
      ":- shell('touch " + marker.string() + "').\n"           // 3 directive
      "roomm(pantry).\n"                                       // 4 unknown predicate
      "connection(kitchen, bedroom, up, 100).\n"               // 5 direction
      "connection(kitchen, bedroom, east, 0).\n"               // 6 cost
      "connection(kitchen, bedroon, east, 100).\n"             // 7 unknown node
      "room(kitchen).\n"                                       // 8 duplicate
      "room(bedroom).\n"                                       // 9
      "connection(kitchen, bedroom, east, -5).\n"              // 10 cost
      "room(shell('touch " + marker.string() + "')).\n"        // 11 not a node
      "connection(kitchen, bedroom, east, 100).\n"             // 12
      "waypoint(kitchen, 0.0, 0.0, 0.0).\n"                    // 13
      "waypoint(bedroom, 1.0, 0.0, 0.0).\n"                    // 14
      "room(attic garage).\n";                                 // 15 syntax
  const fs::path f = tmp.write("errors.pl", text);
  const auto E = Diagnostic::Severity::Error;
  const std::vector<Expected> want = {
      {2, 1, "rule", E, "rules are not allowed"},
      {3, 1, "directive", E, "directives are not allowed"},
      {4, 1, "unknown_predicate", E, "did you mean room/1"},
      {5, 30, "type", E, "north, south, east or west"},
      {6, 36, "type", E, "greater than 0"},
      {7, 1, "unknown_node", E, "did you mean bedroom"},
      {8, 1, "duplicate", Diagnostic::Severity::Warning, ":1"},
      {10, 36, "type", E, "greater than 0"},
      {11, 6, "type", E, "node name"},
      {15, 0, "syntax", E, "syntax error"},  // column checked in its own tests
  };
  const auto ds = engine().check_facts({f});
  ASSERT_EQ(ds.size(), want.size()) << [&] {
    std::string all;
    for (const auto& d : ds) all += d.to_string() + "\n";
    return all;
  }();
  for (std::size_t i = 0; i < want.size(); ++i) {
    SCOPED_TRACE(ds[i].to_string());
    EXPECT_EQ(ds[i].file, f.string());
    EXPECT_EQ(ds[i].line, want[i].line);
    if (want[i].column) {
      EXPECT_EQ(ds[i].column, want[i].column);
    }
    EXPECT_EQ(ds[i].code, want[i].code);
    EXPECT_EQ(ds[i].severity, want[i].severity);
    EXPECT_NE(ds[i].message.find(want[i].message_part), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(marker)) << "a directive in a facts file was run";

  // load_facts: the same errors, nothing loaded, nothing run.
  try {
    engine().load_facts({f});
    FAIL() << "expected FactsError";
  } catch (const FactsError& e) {
    EXPECT_EQ(e.diagnostics().size(), want.size());
    EXPECT_EQ(std::string(e.what()).rfind("9 errors in facts", 0), 0U) << e.what();
  }
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_FALSE(engine().holds("node(pantry)"));
  EXPECT_EQ(route("kitchen", "bedroom")->cost.as_int(), 700);
}

// kb bug (facts.pl unknown_predicate_message): for a predicate name not
// close to any known one, atomic_list_concat/3 is given Name/Arity terms
// and raises a type error, so check_facts() and load_facts() throw
// PrologError instead of reporting a diagnostic.
TEST_F(EngineTest, UnknownPredicateFarFromEveryKnownOne) {
  const fs::path f = tmp.write("far.pl", "room(a).\nwaypoint(a, 0, 0, 0).\nfurniture(sofa, a).\n");
  std::vector<Diagnostic> ds;
  ASSERT_NO_THROW(ds = engine().check_facts({f}));
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].line, 3);
  EXPECT_EQ(ds[0].code, "unknown_predicate");
  EXPECT_NE(ds[0].message.find("connection/4"), std::string::npos) << ds[0].message;  // lists the known ones
  EXPECT_THROW(engine().load_facts({f}), FactsError);
}

TEST_F(EngineTest, FactsCheckerOtherErrors) {
  const fs::path f = tmp.write("more.pl",
                               "room(x).\n"
                               "room(kitchen).\n"
                               "door(kitchen).\n"          // 3 two types
                               "closed(x).\n"              // 4 not a door
                               "connection(x, x, east, 1).\n"  // 5 self loop
                               "room(Var).\n"              // 6 variable
                               "1.\n");                    // 7 not a fact
  const auto ds = errors_in(engine().check_facts({f}));
  V codes;
  for (const auto& d : ds) codes.push_back(std::to_string(d.line) + ":" + d.code);
  EXPECT_EQ(codes, (V{"3:two_types", "4:wrong_type", "5:self_loop", "6:variable", "7:not_a_fact"}));
}

// kb bug (facts.pl read_error_diagnostic): SWI-Prolog's syntax-error
// LinePos is already one past the 0-based column, and the checker adds 1
// again, so positions can point past the end of the line.
TEST_F(EngineTest, SyntaxErrorColumnForAMissingFullStop) {
  const fs::path f = tmp.write("stop.pl", "room(a).\nroom(b)\nroom(c).\n");
  const auto ds = errors_in(engine().check_facts({f}));
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].code, "syntax");
  // At the end of line 2 ("room(b)" is 7 characters: column 8 is just
  // after it), or at the start of line 3; not past the end of line 2.
  const bool end_of_line_2 = ds[0].line == 2 && ds[0].column >= 1 && ds[0].column <= 8;
  const bool start_of_line_3 = ds[0].line == 3 && ds[0].column == 1;
  EXPECT_TRUE(end_of_line_2 || start_of_line_3) << ds[0].to_string();
}

TEST_F(EngineTest, SyntaxErrorColumnForAnUnclosedQuote) {
  const fs::path f = tmp.write("quote.pl", "room(a).\nroom('x\n");
  const auto ds = errors_in(engine().check_facts({f}));
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].code, "syntax");
  EXPECT_EQ(ds[0].line, 2);
  // The clause starts at column 1, the quote at column 6.
  EXPECT_TRUE(ds[0].column == 1 || ds[0].column == 6) << ds[0].to_string();
}

TEST_F(EngineTest, SyntaxErrorColumnInsideALine) {
  const fs::path f = tmp.write("space.pl", "room(a).\nroom(a b).\n");
  const auto ds = errors_in(engine().check_facts({f}));
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].line, 2);
  // At the name, with the fix: a name with spaces is quoted.
  EXPECT_EQ(ds[0].column, 6) << ds[0].to_string();
  EXPECT_NE(ds[0].message.find("quote names with spaces: 'a b'"), std::string::npos) << ds[0].to_string();
}

// Regression (fixed in 69263f0, finite/1): the cost check used to accept
// 1.0Inf, the house loaded, and then every route query in it threw
// domain_error(edge_cost, inf) from '$set_topology'.
TEST_F(EngineTest, InfiniteCostIsRejectedByTheChecker) {
  const fs::path f = tmp.write("inf.pl",
                               "room(a).\nroom(b).\nroom(c).\n"
                               "connection(a, b, east, 1.0Inf).\n"
                               "connection(b, c, east, 1).\n");
  const auto ds = errors_in(engine().check_facts({f}));
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_EQ(ds[0].line, 4);
  EXPECT_EQ(ds[0].code, "type");
  EXPECT_EQ(ds[0].severity, Diagnostic::Severity::Error);
}

// kb bug (prolog_graph.cpp pl_route): an integral cost beyond 2^63 is given
// back through llround(), which overflows: Cost = -9223372036854775808.
TEST_F(EngineTest, HugeIntegerCostsAreNotNegative) {
  const fs::path f = tmp.write("huge.pl",
                               "room(a).\nroom(b).\nroom(c).\n"
                               "connection(a, b, east, 100000000000000000000).\n"
                               "connection(b, c, east, 1).\n");
  ASSERT_NO_THROW(engine().load_facts({f}));
  auto r = route("a", "c");
  ASSERT_TRUE(r);
  double cost = r->cost.kind() == Value::Kind::BigInteger ? std::stod(r->cost.text()) : r->cost.as_double();
  EXPECT_NEAR(cost / 1e20, 1.0, 1e-9) << r->cost.to_prolog();
  EXPECT_EQ(route("b", "c")->cost.as_int(), 1);
}

// --- facts: hostile files fail fast with a clear diagnostic ------------------------

class HostileFacts : public EngineTest {
 protected:
  // Checks `text`, expects exactly one error `code` at line:col, and that
  // loading it leaves the house as it was.
  void expect_refused(const std::string& text, int line, int col, const std::string& code,
                      const std::string& message_part) {
    const fs::path f = tmp.write("hostile.pl", text);
    const auto ds = engine().check_facts({f});
    ASSERT_EQ(ds.size(), 1U);
    EXPECT_EQ(ds[0].file, f.string());
    EXPECT_EQ(ds[0].line, line);
    EXPECT_EQ(ds[0].column, col);
    EXPECT_EQ(ds[0].code, code);
    EXPECT_EQ(ds[0].severity, Diagnostic::Severity::Error);
    EXPECT_NE(ds[0].message.find(message_part), std::string::npos) << ds[0].message;
    EXPECT_THROW(engine().load_facts({f}), FactsError);
    EXPECT_EQ(route("kitchen", "bedroom")->cost.as_int(), 700);
  }
};

TEST_F(HostileFacts, MillionDigitInteger) {
  expect_refused("connection(kitchen, bedroom, east, " + repeat("1", 1000000) + ").\n", 1, 36,
                 "number_too_long", "1000000 digits");
}

TEST_F(HostileFacts, DeeplyNestedTerm) {
  const auto tokens = limit("max_tokens");
  // room ( f ( f ( ...: token k (k >= 3) is at column k + 3.
  expect_refused("room(a).\nroom(" + repeat("f(", 100000) + "a" + repeat(")", 100000) + ").\n", 2,
                 static_cast<int>(tokens + 4), "clause_too_long", "tokens");
}

TEST_F(HostileFacts, DeepPrefixOperatorChain) {
  const auto tokens = limit("max_tokens");
  // room ( - - - ...: the k-th "-" is token k + 2, at column 6 + 2 (k - 1).
  expect_refused("room(a).\nroom(" + repeat("- ", 100000) + "a).\n", 2,
                 static_cast<int>(2 * tokens + 2), "clause_too_long", "tokens");
}

TEST_F(HostileFacts, LongName) {
  expect_refused("room(" + repeat("a", 5000) + ").\n", 1, 6, "name_too_long", "5000");
}

TEST_F(HostileFacts, TwentyMegabyteFile) {
  ASSERT_LT(limit("max_bytes"), 20 * 1024 * 1024);
  const std::string line = "room(abcdefghijklmnopqrstuvwxyz012345).\n";  // 40 bytes
  std::string text = repeat(line, 20 * 1024 * 1024 / line.size());
  text.resize(20 * 1024 * 1024, '\n');
  expect_refused(text, 1, 1, "file_too_large", "20,971,520 bytes");
}

// --- door states and topology changes ----------------------------------------------

TEST_F(EngineTest, DoorStateChangesTheNextRoute) {
  ASSERT_TRUE(engine().holds("set_door_state(door_one, closed)"));
  EXPECT_EQ(engine().first("door_state(door_one, S)")->get<std::string>("S"), "closed");
  EXPECT_FALSE(route("kitchen", "bathroom"));  // door_one is the only way out
  EXPECT_EQ(engine().first("route_blockers(kitchen, bathroom, B)")->get<V>("B"), (V{"door_one"}));
  EXPECT_TRUE(route("bathroom", "bedroom"));   // the rest of the house is fine

  ASSERT_TRUE(engine().holds("set_door_state(door_one, open)"));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);

  ASSERT_TRUE(engine().holds("set_door_state(door_one, unknown)"));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400 + 100);  // default penalty
  auto penalty = engine().first("default_unknown_door_penalty(P)");
  EXPECT_EQ(penalty->get<std::int64_t>("P"), 100);
  auto opt = [](const char* name, Value v) { return Value::list({Value::compound(name, {std::move(v)})}); };
  EXPECT_EQ(route("kitchen", "bathroom", opt("unknown_door_penalty", Value::integer(7)))->cost.as_int(), 407);
  auto fractional = route("kitchen", "bathroom", opt("unknown_door_penalty", Value::real(0.5)));
  ASSERT_TRUE(fractional);
  EXPECT_EQ(fractional->cost.kind(), Value::Kind::Float);
  EXPECT_DOUBLE_EQ(fractional->cost.as_double(), 400.5);
  EXPECT_FALSE(route("kitchen", "bathroom", opt("unknown_doors", Value::atom("forbid"))));

  // Per-query overrides.
  ASSERT_TRUE(engine().holds("set_door_state(door_one, closed)"));
  EXPECT_EQ(route("kitchen", "bathroom", opt("open", atoms({"door_one"})))->cost.as_int(), 400);
  EXPECT_FALSE(route("kitchen", "bathroom"));  // nothing persisted
  ASSERT_TRUE(engine().holds("set_door_state(door_one, open)"));
  EXPECT_FALSE(route("kitchen", "bathroom", opt("closed", atoms({"door_three"}))));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
}

TEST_F(EngineTest, DoorStateWrittenDirectlyIsSeenToo) {
  // The C++ graph is resynced by database generation, however the change
  // was made.
  engine().assertz("doors:state(door_three, closed)");
  EXPECT_FALSE(route("kitchen", "bathroom"));
  EXPECT_TRUE(engine().retract("doors:state(door_three, closed)"));
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
  engine().holds("assertz(doors:state(door_four, closed))");
  EXPECT_FALSE(route("kitchen", "bedroom"));
  engine().holds("retractall(doors:state(_,_))");
  EXPECT_EQ(route("kitchen", "bedroom")->cost.as_int(), 700);
}

TEST_F(EngineTest, RingHouseDetoursAroundClosedDoors) {
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  auto r = route("kitchen", "bathroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, (V{"kitchen", "door_five", "bathroom"}));  // ties: door_five before door_six
  EXPECT_EQ(r->directions, (V{"south", "east"}));
  EXPECT_EQ(r->cost.as_int(), 200);

  engine().holds("set_door_state(door_five, closed)");
  r = route("kitchen", "bathroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, (V{"kitchen", "door_six", "bathroom"}));

  engine().holds("set_door_state(door_six, closed)");
  r = route("kitchen", "bathroom");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->path, kKitchenBathroom);
  EXPECT_EQ(r->cost.as_int(), 400);

  engine().holds("set_door_state(door_one, closed)");
  EXPECT_FALSE(route("kitchen", "bathroom"));
  auto b = engine().first("findall(B, route_blockers(kitchen, bathroom, B), L)");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->get<Value>("L"), Value::list({atoms({"door_five"}), atoms({"door_six"})}));
  auto reach = engine().first("reachable(kitchen, N)");
  EXPECT_EQ(reach->get<V>("N"), (V{"kitchen"}));
}

TEST_F(EngineTest, ClosedInTheFactsUntilTheRobotSaysOtherwise) {
  std::ifstream in(kData / "ring_house.pl");
  std::string ring((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path f = tmp.write("closed.pl", ring + "closed(door_five).\n");
  ASSERT_TRUE(engine().load_facts({f}).empty());
  EXPECT_EQ(engine().first("door_state(door_five, S)")->get<std::string>("S"), "closed");
  EXPECT_EQ(route("kitchen", "bathroom")->path, (V{"kitchen", "door_six", "bathroom"}));
  engine().holds("set_door_state(door_five, open)");
  EXPECT_EQ(route("kitchen", "bathroom")->path, (V{"kitchen", "door_five", "bathroom"}));
}

TEST_F(EngineTest, ReloadingADifferentTopologyChangesRoutes) {
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 200);
  EXPECT_TRUE(route("door_five", "kitchen"));
  ASSERT_TRUE(engine().load_facts({Engine::default_house()}).empty());
  EXPECT_EQ(route("kitchen", "bathroom")->cost.as_int(), 400);
  EXPECT_THROW(route("door_five", "kitchen"), PrologError);
  ASSERT_TRUE(engine().load_facts(Engine::expand_facts_paths({kData / "two_files"})).empty());
  EXPECT_THROW(route("kitchen", "bathroom"), PrologError);
  EXPECT_EQ(route("hall", "study")->cost.as_int(), 5);
}

TEST_F(EngineTest, RobotDoorStatesSurviveAReload) {
  engine().holds("set_door_state(door_one, closed)");
  EXPECT_FALSE(route("kitchen", "bathroom"));
  // New topology generation: the door table must be rebuilt for it.
  ASSERT_TRUE(engine().load_facts({Engine::default_house()}).empty());
  EXPECT_FALSE(route("kitchen", "bathroom"));
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  EXPECT_EQ(route("kitchen", "bathroom")->path, (V{"kitchen", "door_five", "bathroom"}));
  engine().holds("set_door_state(door_five, closed)");
  EXPECT_EQ(route("kitchen", "bathroom")->path, (V{"kitchen", "door_six", "bathroom"}));
}

TEST_F(EngineTest, FactOrderDoesNotChangeAnyRoute) {
  const char* all = "findall(F-T-R, (node(F), node(T), route(F, T, R)), L)";
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  const Value forward = engine().first(all)->get<Value>("L");
  ASSERT_TRUE(engine().load_facts({kData / "ring_house_reversed.pl"}).empty());
  const Value reversed = engine().first(all)->get<Value>("L");
  EXPECT_EQ(forward.as_list().size(), 14U * 14U);  // 14 nodes, all connected
  EXPECT_EQ(forward, reversed);
}

// connection(a, b, east, 100) with connection(a, b, north, 100) (or a
// contradictory connection(b, a, east, 100)) must either be refused or give
// answers that do not depend on fact order. Before 69263f0 they were
// accepted and the route's direction depended on the order of the facts
// (RouteGraph keeps one of equal-cost parallel arcs through an unstable
// std::sort: see RouteGraph.EqualCostParallelArcsGiveTheSameLabels...).
// The checker now refuses them (contradiction).
TEST_F(EngineTest, ContradictoryParallelConnectionsDoNotDependOnFactOrder) {
  std::string filler;
  for (int i = 0; i < 20; ++i)
    filler += "room(r" + std::to_string(i) + ").\nconnection(a, r" + std::to_string(i) + ", west, 100).\n";
  const std::string nodes = "room(a).\nroom(b).\n" + filler;
  const fs::path one = tmp.write("one.pl", nodes +
                                               "connection(a, b, east, 100).\n"
                                               "connection(a, b, north, 100).\n"
                                               "connection(b, a, east, 100).\n");
  const fs::path two = tmp.write("two.pl", nodes +
                                               "connection(b, a, east, 100).\n"
                                               "connection(a, b, north, 100).\n"
                                               "connection(a, b, east, 100).\n");
  // Either the checker refuses the contradiction...
  const auto ds = engine().check_facts({one});
  const bool refused = std::any_of(ds.begin(), ds.end(), [](const Diagnostic& d) {
    return d.severity == Diagnostic::Severity::Error;
  });
  if (refused) return;
  // ...or the answer does not depend on the order of the facts.
  ASSERT_TRUE(engine().load_facts({one}).empty());
  const auto r1 = route("a", "b");
  ASSERT_TRUE(engine().load_facts({two}).empty());
  const auto r2 = route("a", "b");
  ASSERT_TRUE(r1 && r2);
  EXPECT_EQ(r1->directions, r2->directions);
}

// --- threads -------------------------------------------------------------------

TEST_F(EngineTest, FourThreadsRouteConcurrently) {
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  engine().holds("set_door_state(door_five, closed)");
  struct Expect {
    std::string from, to;
    std::optional<V> path;  // none: no route (from or to door_five)
    std::int64_t cost;
  };
  std::vector<Expect> expected;
  const V nodes = engine().first("findall(N, node(N), L)")->get<V>("L");
  int no_route = 0;
  for (const auto& f : nodes)
    for (const auto& t : nodes) {
      auto r = route(f, t);
      if (!r) ++no_route;
      expected.push_back({f, t, r ? std::optional<V>(r->path) : std::nullopt, r ? r->cost.as_int() : 0});
    }
  ASSERT_EQ(no_route, 2 * 14 - 2);  // every route from or to door_five but its own
  std::atomic<int> wrong{0}, errors{0}, done{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 200; ++i) {
        const Expect& x = expected[(static_cast<std::size_t>(i) * 7 + static_cast<std::size_t>(k) * 31) %
                                   expected.size()];
        try {
          auto r = route(x.from, x.to);
          if (r.has_value() != x.path.has_value() || (r && (r->path != *x.path || r->cost.as_int() != x.cost)))
            ++wrong;
        } catch (const std::exception&) {
          ++errors;
        }
        ++done;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(done.load(), 800);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(errors.load(), 0);
  // The main thread's engine is unaffected.
  EXPECT_EQ(route("kitchen", "bathroom")->path, (V{"kitchen", "door_six", "bathroom"}));
}

// Each OS thread gets an engine of its own on first use and keeps it for
// its life (engines are never moved between threads: that aborts
// SWI-Prolog 9.0.4, see the next test).
TEST_F(EngineTest, ThreadsWithoutAnEngineKeepTheirOwn) {
  const std::string main_id = engine().first("thread_self(T), term_string(T, S)")->get<std::string>("S");
  V first, again;
  std::vector<std::thread> threads;
  std::mutex mu;
  for (int i = 0; i < 3; ++i)
    threads.emplace_back([&] {
      auto id = [&] { return engine().first("thread_self(T), term_string(T, S)")->get<std::string>("S"); };
      const std::string a = id(), b = id();
      std::lock_guard lock(mu);
      first.push_back(a);
      again.push_back(b);
    });
  for (auto& t : threads) t.join();
  ASSERT_EQ(first.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NE(first[i], main_id);
    EXPECT_EQ(first[i], again[i]) << "a thread keeps its engine between queries";
  }
  std::set<std::string> distinct(first.begin(), first.end());
  EXPECT_EQ(distinct.size(), 3U) << "concurrent threads have engines of their own";
}

// kb bug: a pooled engine created on one OS thread and lent to another
// keeps the first thread's C-stack base; a transaction (set_door_state/2,
// load_facts) in it then aborts the process ("stack_avail: Assertion
// failed: here > info->c_stack_base"). Holding a Query for the thread's
// life (so that it keeps one engine) avoids it.
TEST_F(EngineTest, ConcurrentDoorChangesFromThreadsWithoutAnEngine) {
  ASSERT_TRUE(engine().load_facts({kData / "ring_house.pl"}).empty());
  std::atomic<int> errors{0};
  std::vector<std::thread> threads;
  const V doors = {"door_two", "door_three", "door_four", "door_six"};
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 200; ++i) {
        try {
          engine().holds("set_door_state(D, S)",
                         {{"D", Value::atom(doors[static_cast<std::size_t>(k)])},
                          {"S", Value::atom(i % 2 ? "open" : "closed")}});
          if (!route("kitchen", "bathroom")) ++errors;  // door_five is never touched
        } catch (const std::exception&) {
          ++errors;
        }
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
}

// Stress test (probabilistic): reloading a house while other threads route
// must be invisible to them (engine.hpp: "a load_facts() is atomic for
// queries run through this API"). It caught two bugs, both fixed: readers
// seeing SWI-Prolog 9.0.4 transactions half committed (node(kitchen)
// failing), and a query routing through a closed door while the graph had
// been rebuilt but its door table not yet.
TEST_F(EngineTest, StressConcurrentReloadsAreInvisibleToQueries) {
  const fs::path house = kData / "ring_house.pl";
  ASSERT_TRUE(engine().load_facts({house}).empty());
  for (const char* d : {"door_one", "door_five", "door_six"})  // the kitchen is shut in
    engine().holds("set_door_state(D, closed)", {{"D", Value::atom(d)}});
  ASSERT_FALSE(route("kitchen", "bathroom"));
  std::atomic<bool> stop{false};
  std::atomic<int> node_missing{0}, errors{0}, through_closed_door{0}, correct{0}, queries{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 3; ++k)
    threads.emplace_back([&, k] {
      Query pin = engine().query("true");
      (void)pin.next();
      while (!stop) {
        try {
          if (k == 0) {
            if (!engine().holds("node(kitchen)")) ++node_missing;
          } else {
            if (route("kitchen", "bathroom")) ++through_closed_door;
            if (route("bathroom", "bedroom")) ++correct;
          }
        } catch (const std::exception&) {
          ++errors;
        }
        ++queries;
      }
    });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  int reloads = 0;
  while (std::chrono::steady_clock::now() < deadline &&
         (node_missing + errors == 0 || through_closed_door == 0)) {
    engine().load_facts({house});
    ++reloads;
  }
  stop = true;
  for (auto& t : threads) t.join();
  const std::string where =
      "in " + std::to_string(queries) + " queries during " + std::to_string(reloads) + " reloads";
  EXPECT_EQ(node_missing.load(), 0) << where;
  EXPECT_EQ(errors.load(), 0) << where;
  EXPECT_EQ(through_closed_door.load(), 0) << where;
  EXPECT_GT(correct.load(), 0);
}

}  // namespace
}  // namespace hestia::kb
