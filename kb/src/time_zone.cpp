// Time zones for the rules (hestia/kb/time_zone.hpp) and their foreign
// predicates in module zone (kb/prolog/zone.pl).
#include "hestia/kb/time_zone.hpp"

#include <SWI-Prolog.h>
#include <date/tz.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "foreign.hpp"

namespace hestia::kb {
namespace {

using std::chrono::seconds;
using std::chrono::system_clock;

const date::time_zone* zone_of(const std::string& name) {
  try {
    return date::locate_zone(name);
  } catch (const std::runtime_error&) {
    throw std::invalid_argument("'" + name + "' is not a time zone of the tz database");
  }
}

// Whole seconds, and what is left of them (a simulated run's fractions).
std::pair<long long, double> split(double t) {
  const double whole = std::floor(t);
  return {static_cast<long long>(whole), t - whole};
}

}  // namespace

bool valid_time_zone(const std::string& zone) {
  if (zone.empty()) return false;
  try {
    date::locate_zone(zone);
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

long utc_offset(const std::string& zone, double utc) {
  const auto [whole, frac] = split(utc);
  (void)frac;
  const date::sys_seconds at{seconds(whole)};
  return static_cast<long>(zone_of(zone)->get_info(at).offset.count());
}

double local_to_utc(const std::string& zone, double local) {
  const auto [whole, frac] = split(local);
  const date::local_seconds wall{seconds(whole)};
  const date::time_zone* z = zone_of(zone);
  const date::local_info i = z->get_info(wall);
  // unique; ambiguous: the first of the two; nonexistent (in the gap):
  // first is the offset before it.
  const long long utc = whole - i.first.offset.count();
  return static_cast<double>(utc) + frac;
}

const std::string& machine_time_zone() {
  static const std::string zone = [] {
    if (const char* tz = std::getenv("TZ"); tz && *tz) {
      std::string name = tz[0] == ':' ? tz + 1 : tz;
      if (valid_time_zone(name)) return name;
    }
    try {
      return date::current_zone()->name();
    } catch (const std::exception&) {
      return std::string("UTC");
    }
  }();
  return zone;
}

namespace {

bool zone_arg(term_t t, std::string* out) {
  char* s = nullptr;
  if (!PL_get_chars(t, &s, CVT_ATOM | CVT_STRING | CVT_EXCEPTION | REP_UTF8 | BUF_STACK)) return false;
  *out = s;
  if (valid_time_zone(*out)) return true;
  return PL_existence_error("time_zone", t);
}

bool number_arg(term_t t, double* out) { return PL_get_float_ex(t, out); }

// The result as an integer when it is one (task times stay integers).
bool unify_number(term_t t, double v) {
  if (v == std::floor(v) && std::abs(v) < 9e15) return PL_unify_int64(t, static_cast<std::int64_t>(v));
  return PL_unify_float(t, v);
}

foreign_t pl_zone_offset(term_t zone, term_t stamp, term_t offset) {
  std::string z;
  double t = 0;
  if (!zone_arg(zone, &z) || !number_arg(stamp, &t)) return false;
  return PL_unify_int64(offset, utc_offset(z, t));
}

foreign_t pl_local_to_utc(term_t zone, term_t local, term_t stamp) {
  std::string z;
  double t = 0;
  if (!zone_arg(zone, &z) || !number_arg(local, &t)) return false;
  return unify_number(stamp, local_to_utc(z, t));
}

foreign_t pl_valid_zone(term_t zone) {
  char* s = nullptr;
  if (!PL_get_chars(zone, &s, CVT_ATOM | CVT_STRING | REP_UTF8 | BUF_STACK)) return false;
  return valid_time_zone(s);
}

foreign_t pl_machine_zone(term_t zone) { return PL_unify_atom_chars(zone, machine_time_zone().c_str()); }

}  // namespace

void register_zone_predicates() {
  PL_register_foreign_in_module("zone", "$zone_offset", 3, reinterpret_cast<pl_function_t>(pl_zone_offset), 0);
  PL_register_foreign_in_module("zone", "$local_to_utc", 3, reinterpret_cast<pl_function_t>(pl_local_to_utc), 0);
  PL_register_foreign_in_module("zone", "$valid_zone", 1, reinterpret_cast<pl_function_t>(pl_valid_zone), 0);
  PL_register_foreign_in_module("zone", "$machine_zone", 1, reinterpret_cast<pl_function_t>(pl_machine_zone), 0);
}

}  // namespace hestia::kb
