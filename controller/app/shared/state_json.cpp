#include "state_json.hpp"

#include "hazard_shapes.hpp"
#include "time_text.hpp"

namespace hestia::controller {

using json = nlohmann::ordered_json;

json door_json(const kb::api::DoorStatus& d) {
  return {{"door", d.door}, {"state", d.state}, {"source", d.source}, {"time", time_json(d.time)}};
}

json state_json(kb::KnowledgeBase& kb) {
  kb::api::StateListing l = kb::api::state_listing(kb.engine());
  l.hazards = with_store_records(kb, std::move(l.hazards));  // who saw each and when
  json doors = json::array(), hazards = json::array(), people = json::array(), objects = json::array();
  for (const auto& d : l.doors) doors.push_back(door_json(d));
  for (const auto& h : l.hazards) hazards.push_back(observed_hazard_json(h));
  for (const auto& s : l.sightings)
    people.push_back({{"person", s.person}, {"room", s.room}, {"time", time_json(s.time)}});
  for (const auto& o : l.objects)
    objects.push_back({{"id", o.id}, {"label", o.label}, {"room", o.room},
                       {"min", {o.min_x, o.min_y, o.min_z}}, {"max", {o.max_x, o.max_y, o.max_z}}});
  return {{"doors", doors}, {"hazards", hazards}, {"people", people}, {"objects", objects}};
}

json event_json(const kb::Event& ev) {
  json detail = json::parse(ev.detail, nullptr, /*allow_exceptions=*/false);
  return {{"seq", ev.seq}, {"time", iso_time(ev.time)}, {"kind", ev.kind}, {"subject", ev.subject},
          {"detail", detail.is_discarded() ? json(ev.detail) : detail}};
}

}  // namespace hestia::controller
