// hestia state: the robot's current dynamic state (doors, hazards, people seen, objects).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>

#include "command.hpp"
#include "text_width.hpp"
#include "time_text.hpp"
#include "subcommand.hpp"

namespace hestia::controller::commands::state {
namespace {


int cmd_state(const KbOptions& a, std::ostream& out, std::ostream& err) {
  Command c(a, out, err);
  kb::Engine& e = c.kb().engine();
  json doors = json::array(), hazards = json::array(), people = json::array();
  for (const auto& s : e.query("door_state(D, S, Src, T)"))
    doors.push_back({{"door", s["D"].as_atom()}, {"state", s["S"].as_atom()},
                     {"source", s["Src"].as_atom()}, {"time", s["T"].as_double()}});
  for (const auto& s : e.query("observed_hazard(Id, K, R, Shape, C)"))
    hazards.push_back({{"id", s["Id"].as_atom()}, {"kind", s["K"].as_atom()}, {"room", s["R"].as_atom()},
                       {"shape", s["Shape"].to_prolog()}, {"confidence", s["C"].as_double()}});
  for (const auto& s : e.query("person_seen(P, R, T)"))
    people.push_back({{"person", s["P"].as_atom()}, {"room", s["R"].as_atom()}, {"time", s["T"].as_double()}});
  json objects = json::array();
  for (const auto& s : e.query("object(Id, L, R, aabb(X0, Y0, Z0, X1, Y1, Z1))"))
    objects.push_back({{"id", s["Id"].as_atom()}, {"label", s["L"].as_atom()}, {"room", s["R"].as_atom()},
                       {"min", {s["X0"].as_double(), s["Y0"].as_double(), s["Z0"].as_double()}},
                       {"max", {s["X1"].as_double(), s["Y1"].as_double(), s["Z1"].as_double()}}});
  if (c.json_mode()) {
    out << json{{"doors", doors}, {"hazards", hazards}, {"people", people}, {"objects", objects}}.dump() << "\n";
    return kOk;
  }
  auto when = [](const json& j) {
    const double t = j["time"].get<double>();
    return t > 0 ? iso_time(t) : std::string("-");
  };
  out << "doors:\n";
  for (const auto& d : doors)
    out << "  " << pad(d["door"].get<std::string>(), 24) << pad(d["state"].get<std::string>(), 8)
        << pad(d["source"].get<std::string>(), 12) << when(d) << "\n";
  out << "observed hazards:" << (hazards.empty() ? " none" : "") << "\n";
  for (const auto& h : hazards)
    out << "  " << h["id"].get<std::string>() << " (" << h["kind"].get<std::string>() << ") in "
        << h["room"].get<std::string>() << ", " << h["shape"].get<std::string>() << ", confidence "
        << h["confidence"].get<double>() << "\n";
  out << "people seen:" << (people.empty() ? " none" : "") << "\n";
  for (const auto& p : people)
    out << "  " << p["person"].get<std::string>() << " in " << p["room"].get<std::string>() << " at "
        << when(p) << "\n";
  out << "objects mapped:" << (objects.empty() ? " none" : "") << "\n";
  for (const auto& o : objects)
    out << "  " << o["id"].get<std::string>() << " (" << o["label"].get<std::string>() << ") in "
        << o["room"].get<std::string>() << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<KbOptions>();
  add_kb_options(&cmd, *a);
  return {[a](std::ostream& out, std::ostream& err) { return cmd_state(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::state
