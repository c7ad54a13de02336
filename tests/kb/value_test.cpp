// Value: construction, accessors and their TypeErrors, equality, and
// to_prolog(), both as exact text and read back by the real Prolog reader
// (to_prolog() promises Prolog syntax "like writeq/1").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "hestia/kb/engine.hpp"
#include "hestia/kb/value.hpp"

namespace hestia::kb {

// How gtest prints a Value in a failure message (found by ADL).
static void PrintTo(const Value& v, std::ostream* os) { *os << kind_name(v.kind()) << ' ' << v.to_prolog(); }

namespace {

Value A(const char* s) { return Value::atom(s); }
Value I(std::int64_t i) { return Value::integer(i); }
Value C(const char* f, std::vector<Value> args) { return Value::compound(f, std::move(args)); }

TEST(Value, KindsAndAccessors) {
  EXPECT_TRUE(Value().is_variable());
  EXPECT_EQ(Value().kind(), Value::Kind::Variable);
  EXPECT_EQ(I(-7).as_int(), -7);
  EXPECT_EQ(I(3).as_double(), 3.0);
  EXPECT_EQ(Value::real(2.5).as_double(), 2.5);
  EXPECT_EQ(A("kitchen").as_atom(), "kitchen");
  EXPECT_EQ(A("kitchen").text(), "kitchen");
  EXPECT_EQ(Value::string("hi").as_string(), "hi");
  EXPECT_EQ(Value::string("hi").text(), "hi");
  EXPECT_EQ(Value::big_integer("123456789012345678901234567890").text(),
            "123456789012345678901234567890");
  const Value f = C("f", {I(1), A("b")});
  EXPECT_EQ(f.functor(), "f");
  EXPECT_EQ(f.text(), "f");
  ASSERT_EQ(f.args().size(), 2U);
  EXPECT_EQ(f.args()[1], A("b"));
  const Value l = Value::list({A("a"), A("b")});
  EXPECT_TRUE(l.is_list());
  EXPECT_EQ(l.as_list().size(), 2U);
  EXPECT_EQ(l.as_atoms(), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(Value::list({}).as_atoms().empty());
  EXPECT_TRUE(I(1).is_number());
  EXPECT_TRUE(Value::real(1).is_number());
  EXPECT_TRUE(Value::big_integer("99999999999999999999").is_number());
  EXPECT_FALSE(A("1").is_number());
}

TEST(Value, WrongKindThrowsTypeErrorNamingBothKinds) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const TypeError& e) {
      return std::string(e.what());
    }
    return std::string("(no TypeError)");
  };
  EXPECT_EQ(message([] { (void)A("x").as_int(); }), "expected integer, got atom");
  EXPECT_EQ(message([] { (void)Value::real(1.5).as_int(); }), "expected integer, got float");
  EXPECT_EQ(message([] { (void)Value::big_integer("1").as_int(); }), "expected integer, got big integer");
  EXPECT_EQ(message([] { (void)Value::string("x").as_atom(); }), "expected atom, got string");
  EXPECT_EQ(message([] { (void)A("x").as_string(); }), "expected string, got atom");
  EXPECT_EQ(message([] { (void)A("x").as_list(); }), "expected list, got atom");
  EXPECT_EQ(message([] { (void)Value::list({}).functor(); }), "expected compound, got list");
  EXPECT_EQ(message([] { (void)A("x").args(); }), "expected compound, got atom");
  EXPECT_EQ(message([] { (void)I(1).text(); }), "expected atom or string, got integer");
  EXPECT_EQ(message([] { (void)Value().as_double(); }), "expected number, got variable");
  EXPECT_EQ(message([] { (void)Value::list({A("a"), I(1)}).as_atoms(); }), "expected atom, got integer");
  EXPECT_STREQ(kind_name(Value::Kind::Compound), "compound");
  EXPECT_STREQ(kind_name(Value::Kind::BigInteger), "big integer");
}

TEST(Value, Equality) {
  EXPECT_EQ(C("f", {I(1), Value::list({A("a")})}), C("f", {I(1), Value::list({A("a")})}));
  EXPECT_NE(A("a"), Value::string("a"));
  EXPECT_NE(I(1), Value::real(1.0));
  EXPECT_NE(C("f", {I(1)}), C("g", {I(1)}));
  EXPECT_NE(C("f", {I(1)}), C("f", {I(1), I(2)}));
  EXPECT_NE(Value::list({}), A("[]"));
  EXPECT_EQ(Value(), Value());
  // A copy owns its data.
  Value original = C("f", {Value::string("text")});
  Value copy = original;
  original = I(0);
  EXPECT_EQ(copy.args()[0].as_string(), "text");
}

TEST(Value, ToPrologText) {
  EXPECT_EQ(A("kitchen").to_prolog(), "kitchen");
  EXPECT_EQ(A("living_room2").to_prolog(), "living_room2");
  EXPECT_EQ(A("Kitchen").to_prolog(), "'Kitchen'");
  EXPECT_EQ(A("_x").to_prolog(), "'_x'");
  EXPECT_EQ(A("hello world").to_prolog(), "'hello world'");
  EXPECT_EQ(A("It's").to_prolog(), "'It\\'s'");
  EXPECT_EQ(A("a\\b").to_prolog(), "'a\\\\b'");
  EXPECT_EQ(A("line\nbreak").to_prolog(), "'line\\nbreak'");
  EXPECT_EQ(A("").to_prolog(), "''");
  EXPECT_EQ(A(",").to_prolog(), "','");
  EXPECT_EQ(A("!").to_prolog(), "!");
  EXPECT_EQ(A(";").to_prolog(), ";");
  EXPECT_EQ(A("=..").to_prolog(), "=..");
  EXPECT_EQ(A("1a").to_prolog(), "'1a'");
  EXPECT_EQ(Value::string("say \"hi\"").to_prolog(), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(I(-42).to_prolog(), "-42");
  EXPECT_EQ(I(INT64_MIN).to_prolog(), "-9223372036854775808");
  EXPECT_EQ(Value::real(1.5).to_prolog(), "1.5");
  EXPECT_EQ(Value::real(100.0).to_prolog(), "100.0");
  EXPECT_EQ(Value().to_prolog(), "_");
  EXPECT_EQ(Value::list({}).to_prolog(), "[]");
  EXPECT_EQ(Value::list({A("a"), I(1), Value::list({})}).to_prolog(), "[a,1,[]]");
  EXPECT_EQ(C("route", {Value::list({A("a")}), I(700)}).to_prolog(), "route([a],700)");
  EXPECT_EQ(C("-", {A("door_one"), A("closed")}).to_prolog(), "door_one-closed");
  EXPECT_EQ(C("=", {A("X"), I(1)}).to_prolog(), "'X' = 1");
  EXPECT_EQ(C(":", {A("house"), C("room", {A("a")})}).to_prolog(), "house:room(a)");
  EXPECT_EQ(C("hello world", {I(1)}).to_prolog(), "'hello world'(1)");
}

// Every value's to_prolog() text, read by Prolog, must give the value back.
// Several do not (kb bugs in value.cpp, see the report):
//  - floats are printed with %.15g, which loses digits: 0.1 + 0.2 -> "0.3";
//  - operator precedence is ignored: 1-(2+3) -> "1-2+3", (1+2)*3 -> "1+2*3",
//    a/(b/c) -> "a/b/c", (a:b):c -> "a:b:c";
//  - a negative number or a prefix operator on the right of an infix
//    operator glues to it: a-(-1) -> "a--1" (a syntax error);
//  - '@' is written infix but is not an operator in SWI-Prolog: "a@b";
//  - the atoms '/*' and '.' are not quoted (the first starts a comment);
//  - symbol atoms as operands: (-)-(-) -> "---";
//  - the atom '[]' is written [], which SWI-Prolog 7+ reads as the empty
//    list, a different term.
TEST(ValueRoundTrip, ToPrologReadsBackAsTheSameTerm) {
  Engine& e = Engine::instance();
  const std::vector<Value> values = {
      // atoms
      A("kitchen"), A("hello world"), A("It's"), A("{}"), A(""), A(","), A("|"), A(";"), A("!"),
      A("-"), A("+"), A("\\"), A("a\\b"), A("ünï"), A("Ünï"), A("_x"), A("\n"), A("a.b"), A("[|]"),
      A("/*"), A("."), A("[]"),
      // strings and numbers
      Value::string("say \"hi\"\n\ttab"), Value::real(1.5), Value::real(100.0), Value::real(-0.0),
      Value::real(1e300), Value::real(1e-5), Value::real(0.1 + 0.2), Value::real(1.0 / 3.0),
      I(-1), I(INT64_MIN), I(INT64_MAX),
      Value::big_integer("-1267650600228229401496703205376"),
      // compounds and operators
      C("f", {A("a"), A("B"), Value::list({I(1), Value::list({})})}),
      C("f", {C(",", {A("a"), A("b")})}), C("=", {A("a"), C(",", {A("b"), A("c")})}),
      C("-", {C("+", {I(1), I(2)}), I(3)}), C("-", {I(1), C("+", {I(2), I(3)})}),
      C("*", {C("+", {I(1), I(2)}), I(3)}), C("/", {A("a"), C("/", {A("b"), A("c")})}),
      C(":", {C(":", {A("a"), A("b")}), A("c")}), C(":", {A("a"), C(":", {A("b"), A("c")})}),
      C("-", {A("a"), I(-1)}), C("-", {A("a"), C("-", {I(1)})}), C("-", {I(1)}),
      C("-", {A("-"), A("-")}), C("=", {A("="), A("=")}), C("@", {A("a"), A("b")}),
      C("==", {A("a"), A("b")}), C("hello world", {I(1)}), C("{}", {A("x")}),
  };
  for (const Value& v : values) {
    const std::string text = v.to_prolog();
    SCOPED_TRACE("to_prolog() = " + text);
    std::optional<Solution> s;
    try {
      s = e.first("catch(term_string(T, S), E, (print_message(silent, E), fail)), with_output_to(string(W), writeq(V))",
                  {{"S", Value::string(text)}, {"V", v}});
    } catch (const Error& err) {
      ADD_FAILURE() << err.what();
      continue;
    }
    if (!s) {
      ADD_FAILURE() << "Prolog cannot read it";
      continue;
    }
    EXPECT_EQ(s->get<Value>("T"), v) << "writeq/1 gives " << s->get<std::string>("W");
  }
}

TEST(ValueRoundTrip, AnswersComeBackAsTheValuesTheyPrintAs) {
  Engine& e = Engine::instance();
  auto s = e.first("X = f('A b', \"str\", [1, 2.5 | T], -(1), 'It''s', {}, [], '[]')");
  ASSERT_TRUE(s);
  const Value& x = (*s)["X"];
  ASSERT_EQ(x.kind(), Value::Kind::Compound);
  ASSERT_EQ(x.args().size(), 8U);
  EXPECT_EQ(x.args()[0], A("A b"));
  EXPECT_EQ(x.args()[1], Value::string("str"));
  // A partial list is kept as '[|]'(H, T).
  EXPECT_EQ(x.args()[2].kind(), Value::Kind::Compound);
  EXPECT_EQ(x.args()[2].functor(), "[|]");
  EXPECT_EQ(x.args()[3], C("-", {I(1)}));
  EXPECT_EQ(x.args()[4], A("It's"));
  EXPECT_EQ(x.args()[5], A("{}"));
  EXPECT_EQ(x.args()[6], Value::list({}));
  // '[]' is an atom distinct from the empty list in SWI-Prolog 7+.
  EXPECT_EQ(x.args()[7], A("[]"));
  EXPECT_NE(x.args()[7], x.args()[6]);
}

}  // namespace
}  // namespace hestia::kb
