// The state file's schema (internal to hestia_kb): its version
// (PRAGMA user_version), the migration steps from version 1 to
// StateStore::kSchemaVersion, and the probes that tell a Hestia state file
// of a given version from another SQLite file.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "hestia/kb/hazard_shape.hpp"
#include "sqlite.hpp"

namespace hestia::kb::schema {

// Statements that compile only against a file of that version (1 ..
// kSchemaVersion).
const std::vector<const char*>& probes(int version);

// Runs every step after `from` up to kSchemaVersion on `c`, setting
// user_version after each, inside the caller's transaction.
void migrate(sqlite::Conn& c, int from);

// A shape stored as Prolog term text by schema version 4 and earlier
// (e.g. "circle(1.0,2.0,0.5)"), or nullopt if it is not one of the shapes
// hazard_shape.hpp knows. Exposed for the migration's tests.
std::optional<HazardShape> shape_from_prolog_text(std::string_view text);

}  // namespace hestia::kb::schema
