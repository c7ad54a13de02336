// facts:'$scan_limits'(+Text, +limits(MaxDigits, MaxName, MaxTokens, MaxProblems), -Problems)
//
// A lexical pre-pass over a caretaker file, run before read_term/3 sees it.
// SWI-Prolog's reader cannot be interrupted while it reads a huge integer
// (~18 s for a million digits) and recurses on deep terms, so anything
// that could make it hang or overflow is refused here first. The pass is
// linear and knows just enough of the syntax (comments, quotes, 0'c) not to
// count what is inside them. Depth is bounded through the number of tokens
// in one clause: a fact has a few dozen, and a term cannot be deeper than
// its token count, brackets or prefix operators alike.
#include <SWI-Prolog.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foreign.hpp"
#include "utf8.hpp"

namespace hestia::kb {
namespace {

struct Problem {
  std::size_t line, col;
  const char* code;
  std::string message;
};

bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }
bool is_alnum(unsigned char c) {
  return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c >= 0x80;
}
bool is_symbol(unsigned char c) {
  return std::string_view("#$&*+-./:<=>?@^~\\").find(static_cast<char>(c)) != std::string_view::npos;
}
bool is_layout(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

const char* const kCharCodeMessage =
    "a 0'c character code: write the character's code as a number instead (0'a is 97), or the character "
    "itself in quotes";
const char* const kRadixMessage =
    "a number followed by a quote (a radix number such as 16'ff): write the number in decimal";

class Scanner {
 public:
  Scanner(std::string_view text, std::size_t max_digits, std::size_t max_name,
          std::size_t max_tokens, std::size_t max_problems)
      : s_(text), max_digits_(max_digits), max_name_(max_name), max_tokens_(max_tokens),
        max_problems_(max_problems) {}

  std::vector<Problem> run() {
    while (i_ < s_.size() && problems_.size() < max_problems_) step();
    return std::move(problems_);
  }
  // The first number written with a quote (0'c or Radix'Digits), after
  // run(): its byte offset (npos: none), code and message.
  const QuotedNumber& first_quoted() const { return first_quoted_; }

 private:
  unsigned char at(std::size_t k) const { return k < s_.size() ? static_cast<unsigned char>(s_[k]) : 0; }

  // Advances one byte, keeping line and column (columns count characters).
  // A code point that Unicode does not have (a UTF-16 surrogate, or above
  // U+10FFFF: SWI-Prolog's reader lets both through from a damaged UTF-8
  // file) is refused here: sub_string/5 cannot represent it, and reading
  // the file on ended in that internal error (found by the fuzz target
  // facts; tests/data/facts/broken has the case).
  void advance() {
    unsigned char c = at(i_);
    if ((c == 0xED && at(i_ + 1) >= 0xA0) || (c == 0xF4 && at(i_ + 1) >= 0x90) || c >= 0xF5)
      report(line_, col_, "not_unicode",
             "a character that is not Unicode (the file is not valid UTF-8 here); save the file as UTF-8");
    ++i_;
    if (c == '\n') {
      ++line_;
      col_ = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++col_;
    }
  }

  void quoted_number(std::size_t line, std::size_t col, const char* code, const char* msg,
                     std::size_t at = std::string_view::npos) {
    if (first_quoted_.offset == std::string_view::npos) first_quoted_ = {at == std::string_view::npos ? i_ : at, code, msg};
    report(line, col, code, msg);
  }

  void report(std::size_t line, std::size_t col, const char* code, std::string msg) {
    problems_.push_back({line, col, code, std::move(msg)});
  }

  void token(std::size_t line, std::size_t col) {
    if (++tokens_ == max_tokens_ + 1)
      report(line, col, "clause_too_long",
             "this clause has more than " + std::to_string(max_tokens_) +
                 " tokens (or nests too deeply); a fact needs far fewer: check for a missing full stop");
  }

  void step() {
    const unsigned char c = at(i_);
    const std::size_t line = line_, col = col_;
    if (is_layout(c)) {
      advance();
    } else if (c == '%') {
      while (i_ < s_.size() && at(i_) != '\n') advance();
    } else if (c == '/' && at(i_ + 1) == '*') {
      advance();
      advance();
      while (i_ < s_.size() && !(at(i_) == '*' && at(i_ + 1) == '/')) advance();
      if (i_ < s_.size()) {
        advance();
        advance();
      }
    } else if (c == '\'' || c == '"' || c == '`') {
      token(line, col);
      advance();
      std::size_t len = 0;
      bool reported = false;
      while (i_ < s_.size() && at(i_) != c) {
        if (at(i_) == '\\') advance();
        advance();
        if (++len > max_name_ && !reported) {
          report(line, col, "name_too_long",
                 "quoted text longer than " + std::to_string(max_name_) + " characters; use a shorter name");
          reported = true;
        }
      }
      advance();
    } else if (is_digit(c)) {
      token(line, col);
      if (c == '0' && at(i_ + 1) == '\'') {  // 0'c character code
        // SWI-Prolog 9.0.4's reader reads freed memory when such a code
        // straddles its 512-byte buffer's end (AddressSanitizer,
        // heap-use-after-free under strtol; fuzz findings 14, 16 and 19):
        // outside text may not hold one at all.
        quoted_number(line, col, "char_code", kCharCodeMessage);
        advance();
        advance();
        if (at(i_) == '\\') advance();
        advance();
        return;
      }
      std::size_t len = 0;
      const std::size_t start = i_;
      while (i_ < s_.size() && is_alnum(at(i_))) {
        advance();
        ++len;
      }
      // Radix'Digits (16'ff): the same reader bug as 0'c (fuzz finding 21).
      if (at(i_) == '\'') quoted_number(line, col, "radix_number", kRadixMessage, start);
      if (len > max_digits_)
        report(line, col, "number_too_long",
               "a number of " + std::to_string(len) + " digits, over the limit of " +
                   std::to_string(max_digits_) + "; costs and coordinates need only a few digits");
    } else if (is_alnum(c)) {
      token(line, col);
      std::size_t len = 0;
      while (i_ < s_.size() && is_alnum(at(i_))) {
        advance();
        ++len;
      }
      if (len > max_name_)
        report(line, col, "name_too_long",
               "a name of " + std::to_string(len) + " characters, over the limit of " +
                   std::to_string(max_name_) + "; use a shorter name");
    } else if (is_symbol(c)) {
      token(line, col);
      const bool end_dot = c == '.' && (i_ + 1 >= s_.size() || is_layout(at(i_ + 1)) || at(i_ + 1) == '%');
      while (i_ < s_.size() && is_symbol(at(i_)) && !end_dot) advance();
      if (end_dot) {
        advance();
        tokens_ = 0;  // end of clause
      }
    } else {
      token(line, col);
      advance();
    }
  }

  std::string_view s_;
  std::size_t max_digits_, max_name_, max_tokens_, max_problems_;
  std::size_t i_ = 0, line_ = 1, col_ = 1, tokens_ = 0;
  QuotedNumber first_quoted_{std::string_view::npos, nullptr, nullptr};
  std::vector<Problem> problems_;
};

bool get_size_arg(term_t t, int n, std::size_t* out) {
  term_t a = PL_new_term_ref();
  std::int64_t v = 0;
  if (!PL_get_arg(n, t, a) || !PL_get_int64_ex(a, &v)) return false;
  if (v <= 0) return PL_domain_error("positive_integer", a);
  *out = static_cast<std::size_t>(v);
  return true;
}

foreign_t pl_scan_limits(term_t text, term_t limits, term_t problems) {
  std::size_t digits = 0, name = 0, tokens = 0, max_problems = 0;
  if (!get_size_arg(limits, 1, &digits) || !get_size_arg(limits, 2, &name) ||
      !get_size_arg(limits, 3, &tokens) || !get_size_arg(limits, 4, &max_problems))
    return false;
  char* s = nullptr;
  std::size_t len = 0;
  std::vector<Problem> found;
  bool ok = false;
  PL_STRINGS_MARK();  // frees the BUF_STACK copy when done
  ok = PL_get_nchars(text, &len, &s, CVT_STRING | CVT_ATOM | CVT_EXCEPTION | REP_UTF8 | BUF_STACK);
  if (ok) found = Scanner({s, len}, digits, name, tokens, max_problems).run();
  PL_STRINGS_RELEASE();
  if (!ok) return false;

  term_t list = PL_copy_term_ref(problems), head = PL_new_term_ref();
  functor_t problem = PL_new_functor(PL_new_atom("problem"), 4);
  for (const Problem& p : found) {
    term_t args = PL_new_term_refs(4);
    if (!PL_put_int64(args + 0, static_cast<std::int64_t>(p.line)) ||
        !PL_put_int64(args + 1, static_cast<std::int64_t>(p.col)) ||
        !PL_put_atom_chars(args + 2, p.code) ||
        !PL_unify_chars(args + 3, PL_STRING | REP_UTF8, p.message.size(), p.message.c_str()))
      return false;
    term_t item = PL_new_term_ref();
    if (!PL_cons_functor_v(item, problem, args) || !PL_unify_list(list, head, list) ||
        !PL_unify(head, item))
      return false;
  }
  return PL_unify_nil(list);
}

// facts:'$utf8_problem'(+File, -Problem): `none`, or problem(Line, Col,
// not_utf8, Message) at the first byte of File that does not begin a
// well-formed UTF-8 sequence. Checked on the bytes, before SWI-Prolog
// decodes the file: its decoder lets a damaged sequence through, and its
// reader then read freed memory on such text (heap-use-after-free in
// 9.0.4, found by the fuzz targets goal and script: docs/fuzzing.md,
// findings 14 and 16). A file that cannot be opened is `none`: reading it
// then gives the reader's own "unreadable" diagnostic.
foreign_t pl_utf8_problem(term_t file, term_t problem) {
  char* name = nullptr;
  if (!PL_get_file_name(file, &name, 0)) return false;
  std::ifstream in(name, std::ios::binary);
  if (!in) return PL_unify_atom_chars(problem, "none");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = utf8::first_invalid(bytes);
  if (!bad) return PL_unify_atom_chars(problem, "none");
  std::size_t line = 1, col = 1;
  for (std::size_t k = 0; k < *bad; ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if (c == '\n') {
      ++line;
      col = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++col;
    }
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(bytes[*bad]));
  const std::string msg = std::string("the file is not valid UTF-8 here (byte ") + hex +
                          " cannot start a character); save the file as UTF-8";
  term_t args = PL_new_term_refs(4);
  term_t item = PL_new_term_ref();
  return PL_put_int64(args + 0, static_cast<std::int64_t>(line)) &&
         PL_put_int64(args + 1, static_cast<std::int64_t>(col)) && PL_put_atom_chars(args + 2, "not_utf8") &&
         PL_unify_chars(args + 3, PL_STRING | REP_UTF8, msg.size(), msg.c_str()) &&
         PL_cons_functor_v(item, PL_new_functor(PL_new_atom("problem"), 4), args) && PL_unify(problem, item);
}

}  // namespace

std::optional<QuotedNumber> first_quoted_number(std::string_view text) {
  Scanner sc(text, text.size() + 1, text.size() + 1, text.size() + 1, 1);
  (void)sc.run();
  if (sc.first_quoted().offset == std::string_view::npos) return std::nullopt;
  return sc.first_quoted();
}

void register_limit_predicates() {
  PL_register_foreign_in_module("facts", "$scan_limits", 3,
                                reinterpret_cast<pl_function_t>(pl_scan_limits), 0);
  PL_register_foreign_in_module("facts", "$utf8_problem", 2,
                                reinterpret_cast<pl_function_t>(pl_utf8_problem), 0);
}

}  // namespace hestia::kb
