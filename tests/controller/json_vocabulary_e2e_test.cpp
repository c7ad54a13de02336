// The real hestia binary speaks one JSON vocabulary (docs/json.md): a
// hazard is the object of `hestia hazards --json` with its
// shape in the one structured form, and every time is an ISO 8601 UTC
// string. And `hestia state --prune [--dry-run]` on a real state file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "hestia/kb/state_store.hpp"
#include "temp_dir_fixture.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using hestia::testing::slurp;

// 2026-12-16T09:00:00Z, or with a fraction of a second ...:00.5Z.
const std::regex kIsoTime(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d{1,3})?Z)");
constexpr double kNine = 1797411600.0;  // 2026-12-16T09:00:00Z

bool iso(const json& j) { return j.is_string() && std::regex_match(j.get<std::string>(), kIsoTime); }

class JsonVocabulary : public hestia::testing::TempDirTest {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // A state file with one observed hazard, a door state and a sighting.
  std::string state() {
    const fs::path db = dir_ / "state.db";
    hestia::kb::StateStore store(db);
    store.put_hazard({"bag_1", "obstacle", "corridor", hestia::kb::hazard::Box{{3.0, 0.2, 0.3}, {0.5, 0.4, 0.6}, 0.5},
                      0.9, "perception", kNine + 0.5});
    store.set_door({"door_one", "closed", "cli", kNine});
    store.record_sighting({"ana", "bedroom", kNine + 60, "perception"});
    return db.string();
  }
  json json_of(std::vector<std::string> args) {
    args.push_back("--json");
    const hestia::testing::Run r = hestia(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }
};

const json kBag = json::parse(R"({"id":"bag_1","kind":"obstacle","room":"corridor","origin":"observed",
  "source":"perception","shape":"box","center":[3.0,0.2,0.3],"size":[0.5,0.4,0.6],"yaw":0.5,
  "confidence":0.9,"time":"2026-12-16T09:00:00.5Z"})");

TEST_F(JsonVocabulary, StateListsTheHazardObjectAndIsoTimes) {
  const json s = json_of({"state", "--state", state()});
  ASSERT_EQ(s["hazards"].size(), 1u) << s;
  EXPECT_EQ(s["hazards"][0], kBag);
  for (const auto& d : s["doors"]) {
    if (d["door"] == "door_one") {
      EXPECT_EQ(d["time"], "2026-12-16T09:00:00Z") << d;
    } else {
      EXPECT_TRUE(d["time"].is_null()) << "a door nobody set has no time: " << d;
    }
  }
  ASSERT_EQ(s["people"].size(), 1u) << s;
  EXPECT_EQ(s["people"][0], json::parse(R"({"person":"ana","room":"bedroom","time":"2026-12-16T09:01:00Z"})"));
  // Text stays readable text: the shape as the rules write it.
  const hestia::testing::Run t = hestia({"state", "--state", (dir_ / "state.db").string()});
  EXPECT_NE(t.out.find("bag_1 (obstacle) in corridor, box(3.0,0.2,0.3,0.5,0.4,0.6,0.5), confidence 0.9"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("ana in bedroom at 2026-12-16T09:01:00Z"), std::string::npos) << t.out;
}

TEST_F(JsonVocabulary, HazardsPrintTheSameObjectAsState) {
  const json h = json_of({"hazards", "--state", state()});
  json bag, step;
  for (const auto& j : h) {
    if (j["id"] == "bag_1") bag = j;
    if (j["id"] == "bath_step") step = j;
  }
  for (const char* extra : {"age_s", "status", "expires_in_s"}) bag.erase(extra);
  EXPECT_EQ(bag, kBag);
  EXPECT_EQ(step["origin"], "marked");
  EXPECT_EQ(step["shape"], "polygon");
  EXPECT_EQ(step["points"], json::parse("[[2.6,-4.5],[3.5,-4.5],[3.5,-3.6],[2.6,-3.6]]"));
  EXPECT_TRUE(step["time"].is_null());
}

TEST_F(JsonVocabulary, LogAndDoorTimesAreIso) {
  const std::string db = state();
  const json d = json_of({"door", "open", "door_one", "--state", db});
  EXPECT_TRUE(iso(d["time"])) << d;
  const json log = json_of({"log", "--state", db});
  ASSERT_GE(log.size(), 4u) << log;
  EXPECT_EQ(log[0]["time"], "2026-12-16T09:00:00.5Z") << log;  // the hazard, with its half second
  for (const auto& e : log) EXPECT_TRUE(iso(e["time"])) << e;
  // The hazard_added event's detail: the hazard object less id and time.
  json want = kBag;
  for (const char* k : {"id", "origin", "time"}) want.erase(k);
  want["replaced"] = false;
  EXPECT_EQ(log[0]["detail"], want) << log[0];
  // A time as the log prints it is a time --since takes back.
  EXPECT_EQ(json_of({"log", "--state", db, "--since", "2026-12-16T09:00:00.5Z"}).size(), log.size() - 1);
}

// A house with door_y, then facts without it: the door's stored state is
// one the facts no longer support.
class StatePrune : public JsonVocabulary {
 protected:
  void SetUp() override {
    JsonVocabulary::SetUp();
    house_ = write("small.pl", "room(a). room(b). door(door_x). door(door_y). connection(a, door_x, east, 1).\n"
                               "connection(door_x, b, east, 1). connection(a, door_y, north, 1).\n"
                               "connection(door_y, b, north, 1).\n");
    db_ = (dir_ / "state.db").string();
    ASSERT_EQ(hestia({"door", "close", "door_y", "--facts", house_.string(), "--state", db_}).code, 0);
    ASSERT_EQ(hestia({"door", "close", "door_x", "--facts", house_.string(), "--state", db_}).code, 0);
    write("small.pl", "room(a). room(b). door(door_x). connection(a, door_x, east, 1).\n"
                      "connection(door_x, b, east, 1).\n");
  }
  hestia::testing::Run state(std::vector<std::string> extra) {
    std::vector<std::string> args{"state", "--facts", house_.string(), "--state", db_};
    args.insert(args.end(), extra.begin(), extra.end());
    return hestia(args);
  }
  fs::path house_;
  std::string db_;
};

TEST_F(StatePrune, DryRunSaysWhatWouldGoAndChangesNothing) {
  const std::string before = slurp(db_);
  hestia::testing::Run r = state({"--prune", "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("would remove 1 record the facts no longer support from " + db_ +
                       " (--dry-run: nothing changed):\n  door door_y: "),
            std::string::npos)
      << r.out;
  EXPECT_EQ(slurp(db_), before) << "a dry run changed the state file";
  r = state({"--prune", "--dry-run", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["dry_run"], true);
  EXPECT_EQ(j["state"], db_);
  ASSERT_EQ(j["pruned"].size(), 1u) << r.out;
  EXPECT_EQ(j["pruned"][0]["kind"], "door");
  EXPECT_EQ(j["pruned"][0]["id"], "door_y");
  EXPECT_FALSE(j["pruned"][0]["why"].get<std::string>().empty());
  EXPECT_EQ(slurp(db_), before);
}

TEST_F(StatePrune, PruneRemovesTheRecordAndSaysSo) {
  hestia::testing::Run r = state({"--prune"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("removed 1 record the facts no longer support from " + db_ + ":\n  door door_y: "),
            std::string::npos)
      << r.out;
  // Gone from the file: no warning about it any more, door_x kept, the
  // removal logged.
  r = state({"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("door_y"), std::string::npos) << r.err;
  const json s = json::parse(r.out);
  ASSERT_EQ(s["doors"].size(), 1u) << r.out;
  EXPECT_EQ(s["doors"][0]["state"], "closed");
  const json log = json::parse(hestia({"log", "--state", db_, "--json"}).out);
  EXPECT_EQ(log.back()["kind"], "door_removed") << log;
  EXPECT_EQ(log.back()["subject"], "door_y") << log;
  // Nothing left to prune.
  r = state({"--prune", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["pruned"], json::array()) << r.out;
  EXPECT_NE(state({"--prune"}).out.find("nothing to prune"), std::string::npos);
}

TEST_F(StatePrune, DryRunNeedsPrune) {
  const hestia::testing::Run r = state({"--dry-run"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--dry-run"), std::string::npos) << r.err;
}

}  // namespace
