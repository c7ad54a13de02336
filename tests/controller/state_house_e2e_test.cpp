// The real hestia binary and the state per house: the default state file
// of each house, a file of another house given with --state, and the
// records of the single default file of older versions (a version 4 file
// built by SQL) moving to the house they belong to, with a note.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../kb/state_v4_schema.hpp"
#include "temp_dir_fixture.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

class StateHouse : public hestia::testing::TempDirTest {
 protected:
  // A copy of the thesis house in a folder of its own: another house.
  fs::path house(const std::string& name) {
    const fs::path folder = dir_ / name;
    fs::create_directories(folder);
    fs::copy_file(fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl", folder / "house.pl");
    return folder;
  }
  // The state files under the houses folder of the test's XDG_DATA_HOME.
  std::vector<fs::path> house_files() {
    std::vector<fs::path> out;
    const fs::path houses = dir_ / "xdg" / "hestia" / "houses";
    if (!fs::exists(houses)) return out;
    for (const auto& e : fs::directory_iterator(houses))
      if (fs::exists(e.path() / "state.db")) out.push_back(e.path() / "state.db");
    return out;
  }
  std::string door_state(const json& state, const std::string& door) {
    for (const auto& d : state["doors"])
      if (d["door"] == door) return d["state"];
    return "";
  }
};

TEST_F(StateHouse, EachHouseHasItsOwnDefaultStateFile) {
  const fs::path a = house("flat_a"), b = house("flat_b");
  hestia::testing::Run r = hestia({"door", "close", "door_one", "--facts", a.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  auto files = house_files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].parent_path().filename().string().rfind("flat_a-", 0), 0u) << files[0];
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "hestia" / "state.db"));

  r = hestia({"state", "--json", "--facts", a.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(door_state(json::parse(r.out), "door_one"), "closed") << r.out;
  r = hestia({"state", "--json", "--facts", b.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(door_state(json::parse(r.out), "door_one"), "closed") << r.out;
  EXPECT_EQ(r.err, "");

  ASSERT_EQ(hestia({"door", "open", "door_two", "--facts", b.string()}).code, 0);
  EXPECT_EQ(house_files().size(), 2u);
}

TEST_F(StateHouse, AStateFileOfAnotherHouseIsNotReplayed) {
  const fs::path a = house("flat_a"), b = house("flat_b");
  const std::string db = (dir_ / "mine.db").string();
  ASSERT_EQ(hestia({"door", "close", "door_one", "--facts", a.string(), "--state", db}).code, 0);
  hestia::testing::Run r = hestia({"state", "--json", "--facts", b.string(), "--state", db});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(door_state(json::parse(r.out), "door_one"), "closed") << r.out;
  EXPECT_NE(r.err.find(db + ": warning: this state file belongs to the house 'flat_a'"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find(":0:0:"), std::string::npos) << r.err;
  r = hestia({"door", "open", "door_one", "--facts", b.string(), "--state", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("belongs to the house 'flat_a'"), std::string::npos) << r.err;
}

TEST_F(StateHouse, TheOldDefaultStateMovesToItsHouseWithANote) {
  // The default file of Hestia before states were per house: schema 4,
  // door_one and a hazard of the thesis house, and a door of another one.
  const fs::path legacy = dir_ / "xdg" / "hestia" / "state.db";
  fs::create_directories(legacy.parent_path());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(legacy.c_str(), &db), SQLITE_OK);
  const std::string sql = std::string(hestia::testing::kStateV4Schema) + R"sql(
INSERT INTO door_state VALUES ('door_one', 'closed', 1.0, 'cli'), ('garage_door', 'open', 2.0, 'cli');
INSERT INTO hazard VALUES ('spill', 'spill', 'kitchen', 'circle(1.0,2.0,0.5)', 1.0, 'cli', 3.0);
INSERT INTO event(time, kind, subject, detail) VALUES (1.0, 'door', 'door_one', '{"state":"closed"}');
)sql";
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);

  hestia::testing::Run r = hestia({"state", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json state = json::parse(r.out);
  EXPECT_EQ(door_state(state, "door_one"), "closed") << r.out;
  ASSERT_EQ(state["hazards"].size(), 1u) << r.out;
  EXPECT_EQ(state["hazards"][0]["id"], "spill");
  EXPECT_NE(r.err.find(legacy.string() + ": warning: moved the records of this house (1 door states, 1 hazards"),
            std::string::npos)
      << r.err;
  const auto files = house_files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_NE(r.err.find(files[0].string()), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(legacy));  // it keeps garage_door

  // Once only; the log moved with the records.
  r = hestia({"state"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("moved the records"), std::string::npos) << r.err;
  r = hestia({"log", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("door_one"), std::string::npos) << r.out;
}

}  // namespace
