// End-to-end: `hestia run` and `hestia demo` as a user runs them.
//
// Scenario tests play every task script in tests/data/scripts/ and
// examples/scripts/ and compare the whole text timeline with its golden
// file, tests/data/scripts/<name>.golden (examples: examples_<name>.golden).
// To regenerate the goldens after an intended change, run
//
//   HESTIA_UPDATE_GOLDENS=1 ctest --test-dir build -R scenario.golden
//
// and review the diff (git diff tests/data/scripts) before committing.
// The bad scripts in tests/data/scripts/bad/ each say on their first line
// where the error must be reported: `% expect: LINE:COL CODE`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A time in JSON: 2026-12-13T08:54:00Z, or with a fraction ...:00.5Z.
const std::regex kIsoTime(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d{1,3})?Z)");
using ::hestia::testing::slurp;

const fs::path kSource = HESTIA_SOURCE_DIR;
const fs::path kScripts = kSource / "tests" / "data" / "scripts";
const fs::path kExamples = kSource / "examples" / "scripts";

struct Result {
  int code = -1;
  std::string out, err;
};

class Dir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("hestia_scenario_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result hestia(std::vector<std::string> args) {
    const auto run = ::hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_);
    if (!run.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return {run.code, run.out, run.err};
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  fs::path dir_;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// --- golden timelines -----------------------------------------------------

struct Scenario {
  fs::path script;
  fs::path golden;
  std::string name;
};

void PrintTo(const Scenario& s, std::ostream* os) { *os << s.script; }

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  for (const auto& [dir, prefix] : {std::pair{kScripts, std::string()}, std::pair{kExamples, std::string("examples_")}}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".pl") {
        const std::string stem = prefix + e.path().stem().string();
        out.push_back({e.path(), kScripts / (stem + ".golden"), stem});
      }
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return out;
}

class Golden : public Dir, public ::testing::WithParamInterface<Scenario> {};

TEST_P(Golden, TimelineMatchesGolden) {
  const Scenario& s = GetParam();
  const Result r = hestia({"run", s.script.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  if (const char* u = std::getenv("HESTIA_UPDATE_GOLDENS"); u && std::string(u) == "1") {
    std::ofstream(s.golden, std::ios::binary) << r.out;
    GTEST_SKIP() << "wrote " << s.golden;
  }
  ASSERT_TRUE(fs::exists(s.golden)) << s.golden << " is missing; make it with HESTIA_UPDATE_GOLDENS=1";
  const std::string want = slurp(s.golden);
  if (r.out == want) return;
  const auto got_lines = lines_of(r.out), want_lines = lines_of(want);
  std::size_t i = 0;
  while (i < got_lines.size() && i < want_lines.size() && got_lines[i] == want_lines[i]) ++i;
  ADD_FAILURE() << s.script << " differs from " << s.golden << " first at line " << i + 1 << ":\n  want: "
                << (i < want_lines.size() ? want_lines[i] : "(end)")
                << "\n  got:  " << (i < got_lines.size() ? got_lines[i] : "(end)")
                << "\n(if intended: HESTIA_UPDATE_GOLDENS=1 ctest --test-dir build -R scenario.golden)";
}

TEST_P(Golden, JsonLinesParseAndMatchTheText) {
  const Scenario& s = GetParam();
  const Result text = hestia({"run", s.script.string()});
  const Result r = hestia({"run", s.script.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), lines_of(text.out).size());
  ASSERT_GE(lines.size(), 2u);
  std::set<std::string> kinds;
  double last = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    json j;
    ASSERT_NO_THROW(j = json::parse(lines[i])) << "line " << i + 1 << ": " << lines[i];
    ASSERT_TRUE(j.is_object());
    for (const char* key : {"time", "time_epoch", "kind", "subject", "message"})
      EXPECT_TRUE(j.contains(key)) << lines[i];
    // The time is ISO 8601 UTC (a fraction only when it has one); epoch
    // seconds beside it are named so (docs/json.md).
    EXPECT_TRUE(std::regex_match(j["time"].get<std::string>(), kIsoTime)) << lines[i];
    EXPECT_GE(j["time_epoch"].get<double>(), last) << "the timeline goes back in time at line " << i + 1;
    last = j["time_epoch"].get<double>();
    // The text line carries the same message.
    EXPECT_NE(lines_of(text.out)[i].find(j["message"].get<std::string>()), std::string::npos) << lines[i];
    kinds.insert(j["kind"].get<std::string>());
  }
  EXPECT_EQ(json::parse(lines.front())["kind"], "start");
  EXPECT_EQ(json::parse(lines.back())["kind"], "end");
  EXPECT_TRUE(kinds.count("decision"));
}

// A route entry is the one route object (controller::Route::to_json): the
// basket the thesis morning passes is in its penalties, and the cost adds up.
TEST_F(Dir, RunJsonRouteEntriesBreakTheCostDown) {
  const Result r = hestia({"run", (fs::path(HESTIA_SOURCE_DIR) / "examples/scripts/thesis_morning.pl").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  int with_basket = 0, routes = 0;
  for (const auto& line : lines_of(r.out)) {
    const json j = json::parse(line);
    if (j["kind"] != "route") continue;
    ++routes;
    for (const char* key : {"leg", "from", "to", "path", "actions", "directions", "cost", "distance", "penalties"})
      EXPECT_TRUE(j.contains(key)) << key << " missing: " << line;
    double sum = j["distance"].get<double>();
    for (const auto& p : j["penalties"]) sum += p["cost"].get<double>();
    EXPECT_EQ(sum, j["cost"].get<double>()) << line;
    for (const auto& p : j["penalties"])
      if (p["kind"] == "hazard" && p["hazard"] == "basket") {
        ++with_basket;
        EXPECT_EQ(p, json::parse(R"({"kind":"hazard","node":"corridor","hazard":"basket","hazard_kind":"obstacle","cost":200})"));
      }
  }
  EXPECT_GE(routes, 2);
  EXPECT_GE(with_basket, 1);
}

// The run's JSON lines speak the vocabulary of every other command
// (docs/json.md): times as ISO 8601 UTC (the task's window
// and the run's end too), a hazard's shape in its one structured form, and
// route and waypoints entries the very objects `hestia route --json` and
// `hestia waypoints --json` print for the same two nodes.
TEST_F(Dir, RunJsonLinesUseTheOneVocabulary) {
  const Result r = hestia({"run", (kExamples / "thesis_morning.pl").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  bool start = false, serve = false, hazard = false, route = false, waypoints = false;
  for (const auto& line : lines_of(r.out)) {
    const json j = json::parse(line);
    if (j["kind"] == "start") {
      start = true;
      EXPECT_EQ(j["end"], "2026-12-13T09:10:00Z") << line;  // 8:50 plus run_for(20)
    }
    if (j["kind"] == "decision" && j["decision"] == "serve") {
      serve = true;
      EXPECT_TRUE(std::regex_match(j["start"].get<std::string>(), kIsoTime)) << line;
      EXPECT_TRUE(std::regex_match(j["end"].get<std::string>(), kIsoTime)) << line;
    }
    if (j["kind"] == "event" && j["event"] == "hazard") {
      hazard = true;
      EXPECT_EQ(j["shape"], "circle") << line;
      EXPECT_EQ(j["center"], json::parse("[3.0, 0.3]")) << line;
      EXPECT_EQ(j["radius"], 0.3) << line;
    }
    // The first route and waypoints entries (no door closed, no hazard yet)
    // hold every field the command prints for their two nodes, as it does.
    for (auto [kind, seen] : {std::pair{"route", &route}, std::pair{"waypoints", &waypoints}}) {
      if (j["kind"] != kind || *seen) continue;
      *seen = true;
      const Result cli = hestia({kind, j["from"].get<std::string>(), j["to"].get<std::string>(), "--json"});
      ASSERT_EQ(cli.code, 0) << cli.err;
      const json want = json::parse(cli.out);
      for (const auto& [k, v] : want.items()) EXPECT_EQ(j[k], v) << k << " in " << line;
    }
  }
  EXPECT_TRUE(start && serve && hazard && route && waypoints) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Scripts, Golden, ::testing::ValuesIn(scenarios()),
                         [](const auto& p) { return p.param.name; });

// --- bad scripts --------------------------------------------------------------

struct Bad {
  fs::path file;
  int line = 0, col = 0;
  std::string code;
};

void PrintTo(const Bad& b, std::ostream* os) { *os << b.file; }

std::vector<Bad> bad_scripts() {
  std::vector<Bad> out;
  const fs::path dir = kScripts / "bad";
  if (!fs::is_directory(dir)) return out;
  const std::regex expect(R"(^% expect: (\d+):(\d+) (\w+))");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".pl") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    Bad b{e.path(), 0, 0, "?"};
    if (std::regex_search(first, m, expect)) b = {e.path(), std::stoi(m[1]), std::stoi(m[2]), m[3]};
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.file < b.file; });
  return out;
}

class BadScript : public Dir, public ::testing::WithParamInterface<Bad> {};

TEST_P(BadScript, ErrorAtItsLineAndColumn) {
  const Bad& b = GetParam();
  ASSERT_NE(b.code, "?") << b.file << " has no `% expect: LINE:COL CODE` first line";
  const Result r = hestia({"run", b.file.string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_EQ(r.out, "") << "nothing runs for a bad script";
  const std::string where = b.file.string() + ":" + std::to_string(b.line) + ":" + std::to_string(b.col) + ": error: ";
  EXPECT_NE(r.err.find(where), std::string::npos) << "want " << where << "\ngot:\n" << r.err;
  EXPECT_NE(r.err.find("[" + b.code + "]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fix them and run again"), std::string::npos) << r.err;

  const Result j = hestia({"run", b.file.string(), "--json"});
  EXPECT_EQ(j.code, 1);
  const json doc = json::parse(j.out);
  EXPECT_EQ(doc["error"], "invalid_script");
  bool found = false;
  for (const auto& d : doc["diagnostics"])
    found = found || (d["line"] == b.line && d["col"] == b.col && d["code"] == b.code);
  EXPECT_TRUE(found) << j.out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScript, ::testing::ValuesIn(bad_scripts()),
                         [](const auto& p) { return p.param.file.stem().string(); });

// --- hestia run -----------------------------------------------------------------

const char* kSmall =
    "start(date(2026, 12, 13), 8:54).\n"
    "robot(living_room).\n"
    "run_for(8).\n"
    "task(pills, ana, medication, kitchen, daily(9:00)).\n"
    "task_reminder(pills, 5).\n"
    "at(8:55:10, door_closed(door_one)).\n"
    "at(8:57, door_opened(door_one)).\n"
    "at(9:01, task_done(pills)).\n";

using RunCmd = Dir;

TEST_F(RunCmd, SameBytesEveryRun) {
  const fs::path s = write("s.pl", kSmall);
  const Result a = hestia({"run", s.string(), "--json"});
  const Result b = hestia({"run", s.string(), "--json"});
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

TEST_F(RunCmd, ReactsToTheDoorAndServesTheTask) {
  const Result r = hestia({"run", write("s.pl", kSmall).string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("door_one closed on the way ahead; re-plan from"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blocked by door_one; waiting (please open door_one)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("door_one opened; re-plan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("end: pills done;"), std::string::npos) << r.out;
}

// The timeline is in the house's time zone (timezone/1), as the rules read
// tasks' times and the script's start/at times: a Berlin house (UTC+1 in
// December) prints, in text, the very lines a house on UTC prints, though
// every instant is an hour earlier; --json's "time" is that local time with
// its offset, "time_epoch" the instant.
TEST_F(RunCmd, TimelineIsInTheHousesTimeZone) {
  const std::string house = slurp(kSource / "facts" / "thesis_house.pl");
  for (const char* zone : {"berlin", "utc"}) fs::create_directories(dir_ / zone);
  write("berlin/house.pl", house + "\ntimezone('Europe/Berlin').\n");
  write("utc/house.pl", house + "\ntimezone('UTC').\n");
  const std::string s = write("s.pl", kSmall).string();
  const Result berlin = hestia({"run", s, "--facts", (dir_ / "berlin" / "house.pl").string()});
  const Result utc = hestia({"run", s, "--facts", (dir_ / "utc" / "house.pl").string()});
  ASSERT_EQ(berlin.code, 0) << berlin.err;
  ASSERT_EQ(utc.code, 0) << utc.err;
  EXPECT_EQ(berlin.out.substr(0, 10), "08:54:00  ") << berlin.out;
  EXPECT_NE(berlin.out.find("medication for ana in kitchen, 09:00:00 to"), std::string::npos) << berlin.out;
  EXPECT_EQ(berlin.out, utc.out);

  const Result bj = hestia({"run", s, "--facts", (dir_ / "berlin" / "house.pl").string(), "--json"});
  const Result uj = hestia({"run", s, "--facts", (dir_ / "utc" / "house.pl").string(), "--json"});
  ASSERT_EQ(bj.code, 0) << bj.err;
  ASSERT_EQ(uj.code, 0) << uj.err;
  const json b0 = json::parse(lines_of(bj.out).at(0)), u0 = json::parse(lines_of(uj.out).at(0));
  EXPECT_EQ(b0["time"], "2026-12-13T08:54:00+01:00") << b0.dump();
  EXPECT_EQ(u0["time"], "2026-12-13T08:54:00Z") << u0.dump();
  EXPECT_DOUBLE_EQ(u0["time_epoch"].get<double>() - b0["time_epoch"].get<double>(), 3600.0);
  // A task's window in the detail stays UTC (docs/json.md): 09:00 in Berlin.
  for (const auto& l : lines_of(bj.out)) {
    const json j = json::parse(l);
    if (j.value("decision", "") == "serve") {
      EXPECT_EQ(j["start"], "2026-12-13T08:00:00Z") << l;
    }
  }
}

TEST_F(RunCmd, LeavesNoStateBehindWithoutStateOption) {
  const Result r = hestia({"run", write("s.pl", kSmall).string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "hestia" / "state.db")) << "the default state file was touched";
}

TEST_F(RunCmd, DecisionsAreInTheStateLog) {
  const fs::path state = dir_ / "state.db";
  const Result r = hestia({"run", write("s.pl", kSmall).string(), "--state", state.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::size_t logged_here = 0;
  for (const auto& l : lines_of(r.out)) {
    const auto k = json::parse(l)["kind"];
    logged_here += k == "decision" || k == "route";
  }
  const Result log = hestia({"log", "--state", state.string(), "--json"});
  ASSERT_EQ(log.code, 0) << log.err;
  const json events = json::parse(log.out);
  std::size_t decisions = 0, doors = 0, seen = 0;
  for (const auto& e : events) {
    decisions += e["kind"] == "decision";
    doors += e["kind"] == "door";
    seen += e["kind"] == "person_seen";
  }
  EXPECT_EQ(decisions, logged_here) << log.out;
  EXPECT_EQ(doors, 2u);
  EXPECT_EQ(seen, 1u) << "the controller records Ana in the kitchen when it brings her";
  // The state the run left: door_one open again, Ana seen in the kitchen.
  const Result st = hestia({"state", "--state", state.string(), "--json"});
  EXPECT_NE(st.out.find("kitchen"), std::string::npos) << st.out;
}

TEST_F(RunCmd, MissingScriptFileIsAnInputError) {
  const Result r = hestia({"run", (dir_ / "nope.pl").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nope.pl: error: cannot read the script: it does not exist [no_file]"), std::string::npos)
      << r.err;
}

TEST_F(RunCmd, UsageErrors) {
  EXPECT_EQ(hestia({"run"}).code, 1);
  EXPECT_EQ(hestia({"run", "a.pl", "--frobnicate"}).code, 1);
  const Result help = hestia({"run", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--json"), std::string::npos);
}

TEST_F(RunCmd, BadFactsAreReportedBeforeTheScript) {
  const fs::path facts = write("house.pl", "room(kitchen).\nconection(kitchen, hall, east, 1).\n");
  const Result r = hestia({"run", write("s.pl", kSmall).string(), "--facts", facts.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("house.pl:2:1: error:"), std::string::npos) << r.err;
}

TEST_F(RunCmd, ScriptCheckedAgainstTheGivenFacts) {
  // The AWS house has no door_one: the same script is wrong there.
  const fs::path aws = kSource / "examples" / "aws_small_house" / "house.pl";
  if (!fs::exists(aws)) GTEST_SKIP() << aws << " absent";
  const Result r = hestia({"run", write("s.pl", kSmall).string(), "--facts", aws.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("[unknown_name]"), std::string::npos) << r.err;
}

TEST_F(RunCmd, WarningForAnEventAfterTheEnd) {
  std::string text = kSmall;
  text += "at(9:30, door_closed(door_two)).\n";
  const Result r = hestia({"run", write("s.pl", text).string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("s.pl:9:1: warning: this event is after the end"), std::string::npos) << r.err;
}

// --- task facts through hestia check and hestia query ---------------------------------

using TaskFacts = Dir;

TEST_F(TaskFacts, CheckReportsBadTasksAtTheirPlace) {
  const std::string house = slurp(kSource / "facts" / "thesis_house.pl");
  const fs::path f = write("house.pl", house +
                                           "task(nap, anna, nap, bedroom, daily(14:00)).\n"
                                           "task(tea, ana, tea, kitchen, hourly(3)).\n"
                                           "task_priority(tea, high).\n");
  const std::size_t base_lines = lines_of(house).size();
  const Result r = hestia({"check", f.string(), "--json"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const json diags = json::parse(r.out);
  std::set<std::pair<std::size_t, std::string>> got;
  for (const auto& d : diags) got.insert({d["line"].get<std::size_t>() - base_lines, d["code"].get<std::string>()});
  EXPECT_TRUE(got.count({1, "unknown_person"})) << r.out;
  EXPECT_TRUE(got.count({2, "type"})) << r.out;
  EXPECT_TRUE(got.count({3, "type"})) << r.out;
}

TEST_F(TaskFacts, PlanNamesTheBlockingDoor) {
  const fs::path state = dir_ / "state.db";
  ASSERT_EQ(hestia({"door", "close", "door_one", "--state", state.string()}).code, 0);
  const Result r = hestia({"query", "task_plan(medication, kitchen, P)", "--state", state.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json p = json::parse(r.out).at(0).at("P");
  EXPECT_EQ(p["functor"], "unreachable") << r.out;
  EXPECT_EQ(p["args"][1], "to_person");
  EXPECT_EQ(p["args"][2], json::array({"door_one"}));
}

// --- hestia demo -----------------------------------------------------------------

using Demo = Dir;

// How long the demo takes is measured in bench/controller_bench.cpp, not here.
TEST_F(Demo, TimelineSummaryAndPicture) {
  const fs::path png = dir_ / "demo.png";
  const Result r = hestia({"demo", "--png", png.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << "no progress display when stdout is not a terminal";
  EXPECT_EQ(r.out.find("\033"), std::string::npos);
  // The issue's morning: Ana in the bedroom, door_one closing, a hazard in the corridor.
  EXPECT_NE(r.out.find("ana is in bedroom"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("door_one closed"), std::string::npos);
  EXPECT_NE(r.out.find("in corridor"), std::string::npos);
  EXPECT_NE(r.out.find("summary: medication done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("picture: " + png.string()), std::string::npos) << r.out;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "hestia" / "state.db"));
}

TEST_F(Demo, ProgressWhenAsked) {
  const Result r = hestia({"demo", "--png", (dir_ / "d.png").string(), "--progress", "always"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\r\033[K["), std::string::npos);
}

TEST_F(Demo, JsonLinesEndWithTheSummary) {
  const Result r = hestia({"demo", "--png", (dir_ / "d.png").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_GE(lines.size(), 3u);
  for (const auto& l : lines) EXPECT_TRUE(json::accept(l)) << l;
  const json last = json::parse(lines.back());
  EXPECT_EQ(last["png"], (dir_ / "d.png").string());
  EXPECT_EQ(last["summary"]["tasks"][0]["task"], "medication");
  EXPECT_EQ(last["summary"]["tasks"][0]["outcome"], "done");
}

TEST_F(Demo, UnwritablePictureIsAnError) {
  const Result r = hestia({"demo", "--png", (dir_ / "no" / "such" / "dir" / "d.png").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("d.png"), std::string::npos) << r.err;
}

}  // namespace
