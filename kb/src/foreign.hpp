// Registration of the foreign predicates the rule modules call. Internal
// to hestia::kb; Engine calls these once, before PL_initialise.
#pragma once

namespace hestia::kb {
void register_graph_predicates();   // module hestia_graph (routing.pl)
void register_limit_predicates();   // module facts (facts.pl)
void register_zone_predicates();    // module zone (zone.pl)
}  // namespace hestia::kb
