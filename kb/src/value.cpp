#include "hestia/kb/value.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace hestia::kb {

const char* kind_name(Value::Kind k) {
  switch (k) {
    case Value::Kind::Variable: return "variable";
    case Value::Kind::Integer: return "integer";
    case Value::Kind::BigInteger: return "big integer";
    case Value::Kind::Float: return "float";
    case Value::Kind::Atom: return "atom";
    case Value::Kind::String: return "string";
    case Value::Kind::List: return "list";
    case Value::Kind::Compound: return "compound";
  }
  return "?";
}

namespace {
[[noreturn]] void wrong_kind(const char* wanted, Value::Kind got) {
  throw TypeError(std::string("expected ") + wanted + ", got " + kind_name(got));
}

bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_alnum(char c) {
  return is_lower(c) || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         static_cast<unsigned char>(c) >= 0x80;
}

bool is_symbol_char(char c) { return std::string_view("#$&*+-./:<=>?@^~\\").find(c) != std::string_view::npos; }

bool is_identifier(const std::string& a) {
  if (a.empty() || !is_lower(a[0])) return false;
  for (char c : a)
    if (!is_alnum(c)) return false;
  return true;
}

bool is_symbol_atom(const std::string& a) {
  if (a.empty()) return false;
  for (char c : a)
    if (!is_symbol_char(c)) return false;
  return true;
}

// Whether an atom reads back as itself without quotes, standing alone: a
// lower-case identifier, a symbol atom such as =.. (but not '.' or one
// that opens a comment), or one of the solo atoms.
bool needs_quotes(const std::string& a) {
  if (a == "[]") return true;  // the atom '[]' is not the empty list
  if (a == "{}" || a == "!" || a == ";") return false;
  if (is_identifier(a)) return false;
  if (is_symbol_atom(a)) return a == "." || a.find("/*") != std::string::npos;
  return true;
}

bool is_word_operator(const std::string& a) {
  for (const char* op : {"is", "mod", "rem", "xor", "div", "rdiv", "divmod", "as", "dynamic",
                         "discontiguous", "initialization", "meta_predicate", "module_transparent",
                         "multifile", "public", "thread_local", "table"})
    if (a == op) return true;
  return false;
}

std::string quoted(const std::string& s, char q) {
  std::string out(1, q);
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == q || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%x\\", u);
      out += buf;
    } else {
      out += c;
    }
  }
  out += q;
  return out;
}

std::string atom_text(const std::string& a) { return needs_quotes(a) ? quoted(a, '\'') : a; }

// The shortest text that reads back as the same double.
std::string float_text(double v) {
  if (std::isnan(v)) return "1.5NaN";
  if (std::isinf(v)) return v > 0 ? "1.0Inf" : "-1.0Inf";
  char buf[64];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s(buf);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  if (s.find('e') != std::string::npos && s.find('.') == std::string::npos)
    s.insert(s.find('e'), ".0");  // 1e+300 is not a Prolog float; 1.0e+300 is
  return s;
}

// Infix is used only for these operators, and only between operands that
// cannot bind to them (so no brackets are ever needed): anything else is
// written in canonical form, f(A, B), which always reads back the same.
bool is_infix(const std::string& f) {
  return f == "-" || f == "=" || f == ":" || f == "/" || f == "+" || f == "*" || f == "==";
}

bool plain_operand(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Atom: {
      // Quoted atoms are safe next to an operator; bare ones only if they
      // are not operators themselves.
      const std::string& a = v.as_atom();
      return needs_quotes(a) || (is_identifier(a) && !is_word_operator(a));
    }
    case Value::Kind::Integer: return v.as_int() >= 0;
    case Value::Kind::Float: return v.as_double() >= 0 && std::isfinite(v.as_double()) && !std::signbit(v.as_double());
    case Value::Kind::BigInteger: return !v.text().empty() && v.text()[0] != '-';
    case Value::Kind::String:
    case Value::Kind::List: return true;
    case Value::Kind::Compound: {
      // f(...) or 'a b'(...), never an operator's term (it may be written
      // infix, or in canonical form glued to the operator beside it).
      const std::string& f = v.functor();
      return (is_identifier(f) && !is_word_operator(f)) || (needs_quotes(f) && !is_symbol_atom(f) && f != "," && f != "|");
    }
    case Value::Kind::Variable: return true;
  }
  return false;
}

constexpr int kMaxPrintDepth = 10000;

}  // namespace

Value Value::integer(std::int64_t v) {
  Value x;
  x.kind_ = Kind::Integer;
  x.int_ = v;
  return x;
}
Value Value::big_integer(std::string digits) {
  Value x;
  x.kind_ = Kind::BigInteger;
  x.text_ = std::move(digits);
  return x;
}
Value Value::real(double v) {
  Value x;
  x.kind_ = Kind::Float;
  x.float_ = v;
  return x;
}
Value Value::atom(std::string name) {
  Value x;
  x.kind_ = Kind::Atom;
  x.text_ = std::move(name);
  return x;
}
Value Value::string(std::string text) {
  Value x;
  x.kind_ = Kind::String;
  x.text_ = std::move(text);
  return x;
}
Value Value::list(std::vector<Value> items) {
  Value x;
  x.kind_ = Kind::List;
  x.items_ = std::move(items);
  return x;
}
Value Value::compound(std::string name, std::vector<Value> args) {
  Value x;
  x.kind_ = Kind::Compound;
  x.text_ = std::move(name);
  x.items_ = std::move(args);
  return x;
}

std::int64_t Value::as_int() const {
  if (kind_ != Kind::Integer) wrong_kind("integer", kind_);
  return int_;
}
double Value::as_double() const {
  if (kind_ == Kind::Float) return float_;
  if (kind_ == Kind::Integer) return static_cast<double>(int_);
  wrong_kind("number", kind_);
}
const std::string& Value::as_atom() const {
  if (kind_ != Kind::Atom) wrong_kind("atom", kind_);
  return text_;
}
const std::string& Value::as_string() const {
  if (kind_ != Kind::String) wrong_kind("string", kind_);
  return text_;
}
const std::string& Value::text() const {
  if (kind_ != Kind::Atom && kind_ != Kind::String && kind_ != Kind::Compound &&
      kind_ != Kind::BigInteger)
    wrong_kind("atom or string", kind_);
  return text_;
}
const std::vector<Value>& Value::as_list() const {
  if (kind_ != Kind::List) wrong_kind("list", kind_);
  return items_;
}
const std::string& Value::functor() const {
  if (kind_ != Kind::Compound) wrong_kind("compound", kind_);
  return text_;
}
const std::vector<Value>& Value::args() const {
  if (kind_ != Kind::Compound) wrong_kind("compound", kind_);
  return items_;
}
std::vector<std::string> Value::as_atoms() const {
  std::vector<std::string> out;
  for (const Value& v : as_list()) out.push_back(v.as_atom());
  return out;
}

std::string Value::to_prolog() const { return to_prolog(0); }

std::string Value::to_prolog(int depth) const {
  if (depth > kMaxPrintDepth) throw TypeError("term nested deeper than " + std::to_string(kMaxPrintDepth) + " to print");
  switch (kind_) {
    case Kind::Variable: return "_";
    case Kind::Integer: return std::to_string(int_);
    case Kind::BigInteger: return text_;
    case Kind::Float: return float_text(float_);
    case Kind::Atom: return atom_text(text_);
    case Kind::String: return quoted(text_, '"');
    case Kind::List: {
      std::string s = "[";
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) s += ',';
        s += items_[i].to_prolog(depth + 1);
      }
      return s + "]";
    }
    case Kind::Compound: {
      if (items_.size() == 2 && is_infix(text_) && plain_operand(items_[0]) && plain_operand(items_[1])) {
        const bool spaced = text_ == "=" || text_ == "==";
        return items_[0].to_prolog(depth + 1) + (spaced ? " " + text_ + " " : text_) +
               items_[1].to_prolog(depth + 1);
      }
      std::string s = atom_text(text_) + "(";
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) s += ',';
        s += items_[i].to_prolog(depth + 1);
      }
      return s + ")";
    }
  }
  return "?";
}

}  // namespace hestia::kb
