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
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "command.hpp"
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
// the same arguments. Returns only if that fails, after saying why.
int run_in_full_binary(const char* const* argv, int argc, std::ostream& out, std::ostream& err) {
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
  err << "hestia: error: cannot start " << full.string() << ": " << std::strerror(e)
      << "\nThis command runs in hestia-full, which is built and installed beside hestia; "
         "rebuild with `cmake --build build` (target hestia-full).\n";
  return kInputError;
}

// CLI11 takes the next word as an option's value even when it is another
// option, so `--closed --state x` would close a door named `--state`. This
// walks argv as CLI11 will (into subcommands, up to `--`) and names the
// option left without a value. Negative numbers (`--pose -1,0,0,0,0,0`) are
// values; `--closed=--odd` says the value is meant.
std::optional<std::string> option_missing_value(const CLI::App& app, int argc, const char* const* argv) {
  const auto looks_like_option = [](const std::string& w) {
    return w.size() > 1 && w[0] == '-' && !std::isdigit(static_cast<unsigned char>(w[1])) && w[1] != '.';
  };
  const CLI::App* cur = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string w = argv[i];
    if (w == "--") break;
    if (!looks_like_option(w)) {
      const auto subs = cur->get_subcommands([&](const CLI::App* s) { return s->check_name(w); });
      if (!subs.empty()) cur = subs.front();
      continue;
    }
    if (w.find('=') != std::string::npos) continue;
    const CLI::Option* opt = cur->get_option_no_throw(w);
    if (!opt || std::min(opt->get_type_size_min(), opt->get_items_expected_min()) <= 0) continue;
    if (i + 1 >= argc) return w + " needs a value";
    const std::string next = argv[i + 1];
    if (next == "--" || looks_like_option(next)) return w + " needs a value (got the option " + next + ")";
    ++i;  // the value, whatever it looks like
  }
  return std::nullopt;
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

  if (const auto missing = option_missing_value(app, argc, argv)) {
    err << "hestia: error: " << *missing << "\n";
    return kInputError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::ostringstream o, r;
    int rc = app.exit(e, o, r);
    out << o.str();
    err << r.str();
    return rc == 0 ? kOk : kInputError;
  }

  for (const Entry& e : entries) {
    if (!e.cmd->parsed()) continue;
    const bool light_binary = binary == Binary::Light;
    const bool forward = light_binary && (e.sub->weight == Weight::Heavy ||
                                          (e.sub->weight == Weight::HeavyWithOptions && e.reg.needs_full &&
                                           e.reg.needs_full()));
    if (forward) return run_in_full_binary(argv, argc, out, err);
    try {
      if (!e.reg.run) {
        err << "hestia: internal error: " << e.sub->name << " has no run code in this binary\n";
        return kInputError;
      }
      return e.reg.run(out, err);
    } catch (const Reported& r) {
      return r.code;
    } catch (const kb::Error& ke) {
      err << "hestia: error: " << ke.what() << "\n";
      return kInputError;
    } catch (const std::exception& se) {
      err << "hestia: internal error: " << se.what() << "\n";
      return kInputError;
    }
  }
  return kInputError;
}

}  // namespace hestia::controller
