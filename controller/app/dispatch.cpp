// The dispatcher: the one table of subcommands, parsing, and handing heavy
// commands to hestia-full (see subcommand.hpp and heavy.hpp).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "command.hpp"
#include "errors.hpp"
#include "split.hpp"
#include "heavy.hpp"
#include "subcommand.hpp"

namespace hestia::controller {

const std::vector<Subcommand>& subcommands() {
  using W = Weight;
  namespace c = commands;
  static const std::vector<Subcommand> table{
      {"route", "Minimum-cost route between two nodes of the house", W::Light, c::route::add},
      {"query", "Run a read-only Prolog goal over the knowledge base", W::Light, c::query::add},
      {"check", "Check facts files: schema, names, contradictions, reachability", W::Light, c::check::add},
      {"test", "Run a house's own rule unit tests (.plt files beside its facts)", W::Light, c::test::add},
      {"door", "Set a door's state, durably (written to the state file first)", W::Light, c::door::add},
      {"state", "The robot's current dynamic state: doors, hazards, people seen", W::Light, c::state::add},
      {"log", "The history of every change to the dynamic state", W::Light, c::log::add},
      {"waypoints", "A route as metric poses for a robot base (Nav2-style YAML, or JSON)", W::Light,
       c::waypoints::add},
      // Heavy: its plan and cloud endpoints run hestia-full's code (serve/heavy_endpoints.hpp);
      // the command itself is light, linked into both (commands/serve.cpp).
      {"serve", "The knowledge base as an HTTP/JSON service for tablets, the console and robots (docs/serve.md)",
       W::HeavyWithOptions, c::serve::add},
      {"token", "Bearer tokens of `hestia serve`: create (printed once), list, revoke", W::Light, c::token::add},
      {"console", "Interactive query console: friendly commands and read-only Prolog goals", W::Light,
       c::console::add},
      {"plan", "Metric path along the route between two nodes, over an occupancy map", W::Heavy, c::plan::add},
      {"map",
       "Draw the house: map, rooms, doors by state, hazards, connections; `map rooms`: propose rooms; "
       "`map octomap`: maps from point clouds",
       W::Heavy, c::map::add},
      {"people", "Known people: enrol, identify, list, forget (faces or bodies)", W::Heavy, c::people::add},
      {"perceive", "Hazards, door states and objects from point clouds, into the state file", W::Heavy,
       c::perceive::add},
      {"hazards", "Every hazard: marked by caretakers or observed, with source, room and age", W::Light,
       c::hazards::add},
      {"run",
       "Play a task script on the simulated robot: a timeline of every event, decision, route and waypoint",
       W::HeavyWithOptions, c::run::add},
      {"demo", "The main job: a morning routine in the thesis house, with a picture of the route", W::Heavy,
       c::demo::add},
  };
  return table;
}

namespace {

// Replaces this process with hestia-full, installed beside this binary, and
// the same arguments. Returns only if that fails, throwing why.
[[noreturn]] void run_in_full_binary(const char* const* argv, int argc, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path full = (ec ? fs::path(".") : self.parent_path()) / "hestia-full";
  std::vector<char*> args;
  args.push_back(const_cast<char*>(full.c_str()));
  for (int i = 1; i < argc; ++i) args.push_back(const_cast<char*>(argv[i]));
  args.push_back(nullptr);
  out.flush();
  err.flush();
  std::cout.flush();
  std::cerr.flush();
  ::execv(full.c_str(), args.data());
  const int e = errno;
  throw CommandError("no_full_binary", "cannot start " + full.string() + ": " + std::strerror(e),
                     "this command runs in hestia-full, which is built and installed beside hestia; "
                     "rebuild with `cmake --build build` (target hestia-full)",
                     {{"binary", full.string()}}, kInputError, 500);
}

// Where in the command line an error is: the deepest subcommand named in
// argv (walked as CLI11 will, into subcommands, skipping option values, up
// to `--`), and the first option left without a value, if any.
struct ArgvWalk {
  const CLI::App* command;
  std::optional<std::string> missing_value;  // "--closed needs a value ..."
  std::string option;                         // the option missing its value
};

bool looks_like_option(const std::string& w) {
  return w.size() > 1 && w[0] == '-' && !std::isdigit(static_cast<unsigned char>(w[1])) && w[1] != '.';
}

// CLI11 takes the next word as an option's value even when it is another
// option, so `--closed --state x` would close a door named `--state`. The
// walk names the option left without a value. Negative numbers (`--pose
// -1,0,0,0,0,0`) are values; `--closed=--odd` says the value is meant.
ArgvWalk walk_argv(const CLI::App& app, int argc, const char* const* argv) {
  ArgvWalk r{&app, std::nullopt, {}};
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    if (w == "--") break;
    if (!looks_like_option(w)) {
      const auto subs = r.command->get_subcommands([&](const CLI::App* s) { return s->check_name(w); });
      if (!subs.empty()) r.command = subs.front();
      continue;
    }
    if (w.find('=') != std::string::npos) continue;
    const CLI::Option* opt = r.command->get_option_no_throw(w);
    if (!opt || std::min(opt->get_type_size_min(), opt->get_items_expected_min()) <= 0) continue;
    if (r.missing_value) continue;
    if (i + 1 >= argc) {
      r.missing_value = w + " needs a value";
      r.option = w;
      continue;
    }
    const std::string next = argv[i + 1];
    if (next == "--" || looks_like_option(next)) {
      r.missing_value = w + " needs a value (got the option " + next + ")";
      r.option = w;
      continue;
    }
    ++i;  // the value, whatever it looks like
  }
  return r;
}

// --json given to the command (before `--`): how a parse error knows to
// answer in JSON too, since the options were not parsed.
bool argv_asks_json(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    if (w == "--") break;
    if (w == "--json") return true;
  }
  return false;
}

// "hestia map rooms" for the `rooms` subcommand of `map`.
std::string command_path(const CLI::App* cmd) {
  std::string path;
  for (; cmd; cmd = cmd->get_parent()) path = cmd->get_name() + (path.empty() ? "" : " " + path);
  return path;
}

std::string help_hint(const CLI::App* cmd) {
  if (!cmd->get_parent()) return "`hestia --help` lists the commands";
  return "`" + command_path(cmd) + " --help` shows the options";
}

// The closest of `names` to `word`, if close enough to be what was meant.
std::optional<std::string> closest_name(const std::string& word, const std::vector<std::string>& names) {
  // One edit per four letters: `rout` is route, `qeury` query, `foo` nothing.
  std::optional<std::string> best;
  std::size_t best_d = 2 + word.size() / 4;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(word, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

std::vector<std::string> subcommand_names(const CLI::App* cmd) {
  std::vector<std::string> names;
  for (const CLI::App* s : cmd->get_subcommands([](const CLI::App*) { return true; })) names.push_back(s->get_name());
  return names;
}

UsageError unknown_command(const CLI::App* parent, const std::string& word) {
  // "map roms" for a word under `hestia map`
  const std::string where =
      parent->get_parent() ? command_path(parent).substr(std::string("hestia ").size()) + " " : "";
  std::string message = "unknown command '" + where + word + "'";
  json extra{{"command", where + word}};
  if (const auto best = closest_name(word, subcommand_names(parent))) {
    message += "; did you mean '" + where + *best + "'?";
    extra["suggestions"] = json::array({where + *best});
  } else {
    extra["suggestions"] = json::array();
  }
  return UsageError(message, help_hint(parent), "unknown_command", extra);
}

// `hestia foo`: the first word names no command.
std::optional<UsageError> unknown_top_command(const CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2) return std::nullopt;
  const std::string w = argv[1];
  if (w.empty() || w[0] == '-') return std::nullopt;
  if (!app.get_subcommands([&](const CLI::App* s) { return s->check_name(w); }).empty()) return std::nullopt;
  return unknown_command(&app, w);
}

std::string join(const std::vector<std::string>& xs, const std::string& sep) {
  std::string out;
  for (const auto& x : xs) out += (out.empty() ? "" : sep) + x;
  return out;
}

bool is_number(const std::string& text, double* value = nullptr) {
  std::size_t used = 0;
  try {
    const double x = std::stod(text, &used);
    if (value) *value = x;
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size();
}

// CLI11's ParseError in our words. CLI11 gives no structured data, only its
// message: the messages of CLI11 2.1 are read here, and one that does not
// match keeps CLI11's text (still in the `hestia: error:` form).
UsageError reworded(const CLI::ParseError& e, const ArgvWalk& where) {
  const std::string what = e.what();
  const CLI::App* cmd = where.command;
  const std::string hint = help_hint(cmd);
  std::smatch m;
  if (dynamic_cast<const CLI::ValidationError*>(&e)) {
    // "NAME: VALUE not in {a,b,c}" (IsMember, CheckedTransformer)
    static const std::regex choice(R"(^([^:]+): (.*) not in \{(.*)\}$)");
    // "NAME: Value VALUE not in range LO to HI" (Range, PositiveNumber, NonNegativeNumber)
    static const std::regex range(R"(^([^:]+): Value (.*) not in range (\S+) to (\S+)$)");
    if (std::regex_match(what, m, choice)) {
      const auto choices = split(m[3].str(), ',');
      return UsageError(m[1].str() + ": '" + m[2].str() + "' is not one of: " + join(choices, ", "), hint,
                        "invalid_choice", {{"option", m[1].str()}, {"value", m[2].str()}, {"choices", choices}});
    }
    if (std::regex_match(what, m, range)) {
      const std::string name = m[1].str(), value = m[2].str();
      double v = 0, lo = 0, hi = 0;
      if (!is_number(value, &v))
        return UsageError(name + ": '" + value + "' is not a number", hint, "not_a_number",
                          {{"option", name}, {"value", value}});
      is_number(m[3].str(), &lo);
      is_number(m[4].str(), &hi);
      std::string rule;
      std::ostringstream b;
      if (hi > 1e300) {
        rule = v < 0 ? "must not be negative" : "must be greater than 0";
      } else {
        b << "must be from " << lo << " to " << hi;
        rule = b.str();
      }
      return UsageError(name + ": '" + value + "' is out of range: it " + rule, hint, "out_of_range",
                        {{"option", name}, {"value", value}});
    }
  }
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    static const std::regex convert(R"(^Could not convert: (\S+) = (.*)$)");
    static const std::regex allowed(R"(^The value (.*) is not an allowed value for (\S+)$)");
    if (std::regex_match(what, m, convert)) {
      const std::string name = m[1].str(), value = m[2].str();
      const std::string problem = is_number(value) ? "is not a whole number" : "is not a number";
      return UsageError(name + ": '" + value + "' " + problem, hint, "not_a_number",
                        {{"option", name}, {"value", value}});
    }
    if (std::regex_match(what, m, allowed))
      return UsageError(m[2].str() + ": '" + m[1].str() + "' is not an allowed value", hint, "invalid_choice",
                        {{"option", m[2].str()}, {"value", m[1].str()}});
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    static const std::regex required(R"(^(\S+) is required$)");
    if (std::regex_match(what, m, required)) {
      const std::string name = m[1].str();
      std::string message = command_path(cmd) + " needs " + name;
      if (const CLI::Option* o = cmd->get_option_no_throw(name); o && !o->get_description().empty())
        message += " (" + o->get_description() + ")";
      return UsageError(message, hint, "missing_argument", {{"option", name}});
    }
    if (what.rfind("A subcommand is required", 0) == 0 || what.find("subcommand") != std::string::npos) {
      if (!cmd->get_parent())
        return UsageError("give a command, e.g. `hestia route kitchen bedroom`", hint, "missing_command");
      return UsageError(command_path(cmd) + " needs a subcommand: " + join(subcommand_names(cmd), ", "), hint,
                        "missing_command", {{"choices", subcommand_names(cmd)}});
    }
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    static const std::regex extras(R"(^The following arguments? (?:was|were) not expected: (.*)$)");
    if (std::regex_match(what, m, extras)) {
      auto words = split(m[1].str(), ' ');
      std::reverse(words.begin(), words.end());  // CLI11 lists them last first
      const std::string& first = words.front();
      if (looks_like_option(first)) {
        return UsageError("unknown option '" + first + "' for " + command_path(cmd), hint, "unknown_option",
                          {{"option", first}});
      }
      const auto subs = subcommand_names(cmd);
      if (!subs.empty() && closest_name(first, subs)) return unknown_command(cmd, first);
      std::string quoted;
      for (const auto& w : words) quoted += (quoted.empty() ? "'" : ", '") + w + "'";
      return UsageError(std::string("unexpected argument") + (words.size() > 1 ? "s " : " ") + quoted + " for " +
                            command_path(cmd),
                        hint, "extra_arguments", {{"arguments", words}});
    }
  }
  return UsageError(what, hint);
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err, Binary binary) {
  CLI::App app{"Hestia: the knowledge base and controller of an assistive home robot.\n"
               "Facts about the house live in an embedded SWI-Prolog engine; routes come\n"
               "from its rules. Exit codes: 0 success, 1 usage or input error, 2 no answer.",
               "hestia"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hestia 0.1.0");

  struct Entry {
    const Subcommand* sub;
    CLI::App* cmd;
    Registered reg;
  };
  std::vector<Entry> entries;
  for (const Subcommand& s : subcommands()) {
    CLI::App* cmd = app.add_subcommand(s.name, s.summary);
    entries.push_back({&s, cmd, s.add(*cmd)});
  }

  // Errors before the command runs: the command line itself.
  const ArgvWalk where = walk_argv(app, argc, argv);
  const bool json_asked = argv_asks_json(argc, argv);
  const auto usage_failed = [&](const UsageError& u) {
    return print_error(report_error(std::make_exception_ptr(u)), json_asked, out, err);
  };
  if (auto unknown = unknown_top_command(app, argc, argv)) return usage_failed(*unknown);
  if (where.missing_value)
    return usage_failed(UsageError(*where.missing_value, help_hint(where.command), "missing_value",
                                   {{"option", where.option}}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    std::ostringstream o, r;
    app.exit(e, o, r);
    out << o.str();
    err << r.str();
    return kOk;
  } catch (const CLI::ParseError& e) {
    return usage_failed(reworded(e, where));
  }

  // Whether the parsed command answers in JSON, so its error does too: what
  // its registration says, else its (deepest parsed subcommand's) --json.
  const auto answers_in_json = [](const Entry& e) {
    if (e.reg.json) return e.reg.json();
    const CLI::App* cmd = e.cmd;
    for (bool deeper = true; deeper;) {
      deeper = false;
      for (const CLI::App* s : cmd->get_subcommands())
        if (s->parsed()) {
          cmd = s;
          deeper = true;
          break;
        }
    }
    const CLI::Option* j = cmd->get_option_no_throw("--json");
    return j && j->count() > 0;
  };
  for (const Entry& e : entries) {
    if (!e.cmd->parsed()) continue;
    const bool light_binary = binary == Binary::Light;
    const bool forward = light_binary && (e.sub->weight == Weight::Heavy ||
                                          (e.sub->weight == Weight::HeavyWithOptions && e.reg.needs_full &&
                                           e.reg.needs_full()));
    try {
      if (forward) run_in_full_binary(argv, argc, out, err);
      if (!e.reg.run) throw std::logic_error(std::string(e.sub->name) + " has no run code in this binary");
      return e.reg.run(out, err);
    } catch (...) {
      // The one place a command's error is shown (errors.hpp).
      return print_error(report_error(std::current_exception(), engine_error_context(Surface::Cli)),
                         answers_in_json(e), out, err);
    }
  }
  return kInputError;
}

}  // namespace hestia::controller
