// A Prolog term copied out of the engine into plain C++ data.
//
// Contract
// - A Value owns its data: it stays valid after the query that produced it
//   is closed, and it may be moved between threads freely (it is a plain
//   value type; concurrent reads are safe, writes need external locking).
// - Text is UTF-8. Integers that do not fit in 64 bits are kept as their
//   decimal text (Kind::BigInteger). A SWI-Prolog dict is a String holding
//   its written form (e.g. "point{x:1,y:2}").
// - Accessors (as_int(), as_atom(), ...) throw hestia::kb::TypeError,
//   naming the expected and actual kind, when the Value is of another kind.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace hestia::kb {

class TypeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Value {
 public:
  enum class Kind { Variable, Integer, BigInteger, Float, Atom, String, List, Compound };

  Value() = default;  // an unbound variable
  static Value integer(std::int64_t v);
  static Value big_integer(std::string digits);
  static Value real(double v);
  static Value atom(std::string name);
  static Value string(std::string text);
  static Value list(std::vector<Value> items);
  static Value compound(std::string name, std::vector<Value> args);

  Kind kind() const { return kind_; }
  bool is_variable() const { return kind_ == Kind::Variable; }
  bool is_atom() const { return kind_ == Kind::Atom; }
  bool is_list() const { return kind_ == Kind::List; }
  bool is_number() const {
    return kind_ == Kind::Integer || kind_ == Kind::Float || kind_ == Kind::BigInteger;
  }

  std::int64_t as_int() const;
  double as_double() const;              // integers convert
  const std::string& as_atom() const;
  const std::string& as_string() const;  // a Prolog string
  const std::string& text() const;       // atom, string, functor name or big integer digits
  const std::vector<Value>& as_list() const;
  const std::string& functor() const;    // compound name
  const std::vector<Value>& args() const;
  std::vector<std::string> as_atoms() const;  // a list of atoms

  // The term in Prolog syntax: it reads back as the same term. Atoms are
  // quoted where needed; a - b, a = b and the like are written infix when
  // their operands need no brackets, any other compound in canonical form
  // f(A, B). Throws TypeError for a term nested over 10 000 deep.
  std::string to_prolog() const;

  friend bool operator==(const Value&, const Value&) = default;

 private:
  std::string to_prolog(int depth) const;

  Kind kind_ = Kind::Variable;
  std::int64_t int_ = 0;
  double float_ = 0.0;
  std::string text_;
  std::vector<Value> items_;
};

const char* kind_name(Value::Kind k);

}  // namespace hestia::kb
