// The state file's schema version 4 as released (before hazard shapes were
// stored structurally and files belonged to a house), for tests that build
// an old file by SQL rather than with StateStore.
#pragma once

namespace hestia::testing {

inline constexpr const char* kStateV4Schema = R"sql(
CREATE TABLE door_state(door TEXT PRIMARY KEY, state TEXT CHECK(state IN ('open','closed','unknown')), time REAL,
  source TEXT NOT NULL DEFAULT 'unknown');
CREATE TABLE hazard(id TEXT PRIMARY KEY NOT NULL, kind TEXT NOT NULL, room TEXT NOT NULL, shape TEXT NOT NULL,
  confidence REAL NOT NULL CHECK(confidence >= 0 AND confidence <= 1), source TEXT NOT NULL, time REAL NOT NULL);
CREATE TABLE person_seen(person TEXT PRIMARY KEY NOT NULL, room TEXT NOT NULL, time REAL NOT NULL, source TEXT NOT NULL);
CREATE TABLE person(id TEXT PRIMARY KEY NOT NULL, name TEXT NOT NULL, time REAL NOT NULL);
CREATE TABLE person_sample(id INTEGER PRIMARY KEY, person TEXT NOT NULL REFERENCES person(id) ON DELETE CASCADE,
  extractor TEXT NOT NULL, feature BLOB NOT NULL, image BLOB, time REAL NOT NULL);
CREATE TABLE event(seq INTEGER PRIMARY KEY AUTOINCREMENT, time REAL NOT NULL, kind TEXT NOT NULL CHECK(length(kind) > 0),
  subject TEXT NOT NULL, detail TEXT NOT NULL);
CREATE TABLE object(id TEXT PRIMARY KEY NOT NULL, label TEXT NOT NULL, room TEXT NOT NULL,
  min_x REAL NOT NULL, min_y REAL NOT NULL, min_z REAL NOT NULL, max_x REAL NOT NULL, max_y REAL NOT NULL,
  max_z REAL NOT NULL, points INTEGER NOT NULL, source TEXT NOT NULL, time REAL NOT NULL);
PRAGMA user_version = 4;
)sql";

}  // namespace hestia::testing
