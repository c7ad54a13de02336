// hestia door | state | log: the robot's dynamic state, made durable in the
// state file before the knowledge base sees it.
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "json_value.hpp"

namespace hestia::controller {

using kb::Value;

int cmd_door(const DoorArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  kb::KnowledgeBase& kb = c.kb(/*writes=*/true);
  const std::string state = a.action == "close" ? "closed" : a.action;
  std::string previous;
  try {
    if (auto s = kb.engine().first("door_state(D, S)", {{"D", Value::atom(a.door)}}))
      previous = (*s)["S"].as_atom();
    const double now = kb::KnowledgeBase::now();
    const std::int64_t seq = kb.set_door_state(a.door, state, a.source, now);
    if (c.json_mode()) {
      out << json{{"door", a.door}, {"state", state}, {"previous", previous}, {"source", a.source},
                  {"time", now}, {"seq", seq}}
                 .dump()
          << "\n";
    } else {
      out << a.door << ": " << previous << " -> " << state << " (event " << seq << ", saved in "
          << kb.store()->path().string() << ")\n";
    }
    return kOk;
  } catch (const kb::PrologError& e) {
    c.fail(e);
  } catch (const kb::StateError& e) {
    c.fail(e);
  }
}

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
    out << "  " << std::left << std::setw(24) << d["door"].get<std::string>() << std::setw(8)
        << d["state"].get<std::string>() << std::setw(12) << d["source"].get<std::string>() << when(d)
        << std::right << "\n";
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

int cmd_log(const LogArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  double since = -std::numeric_limits<double>::infinity();
  if (!a.since.empty()) {
    try {
      since = parse_time(a.since, kb::KnowledgeBase::now());
    } catch (const std::invalid_argument& e) {
      c.fail("usage", e.what(), kInputError);
    }
  }
  const kb::StateStore* store = c.kb().store();
  json list = json::array();
  if (store) {
    for (const kb::Event& ev : store->events(since, a.limit)) {
      json detail = json::parse(ev.detail, nullptr, /*allow_exceptions=*/false);
      if (c.json_mode()) {
        list.push_back({{"seq", ev.seq}, {"time", ev.time}, {"kind", ev.kind}, {"subject", ev.subject},
                        {"detail", detail.is_discarded() ? json(ev.detail) : detail}});
      } else {
        out << iso_time(ev.time) << "  #" << std::left << std::setw(5) << ev.seq << std::setw(16) << ev.kind
            << std::setw(20) << ev.subject << std::right << ev.detail << "\n";
      }
    }
  }
  if (c.json_mode()) out << list.dump() << "\n";
  return kOk;
}

}  // namespace hestia::controller
