// End-to-end tests of `hestia test` (issue #9) on the real binary: the
// bundled houses' own tests pass, failures say what was expected and got,
// hostile tests are stopped and the run goes on, bad files are located.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Result = hestia::testing::Run;

const fs::path kSource = HESTIA_SOURCE_DIR;

class HouseTest : public hestia::testing::TempDirTest {
 protected:
  // A house folder in the temp dir: a copy of the thesis house and, if
  // given, a test file beside it.
  fs::path house_with_tests(const std::string& plt_text, const std::string& name = "house.plt") {
    const fs::path house = dir_ / "house";
    fs::create_directories(house);
    fs::copy_file(kSource / "facts" / "thesis_house.pl", house / "thesis_house.pl",
                  fs::copy_options::overwrite_existing);
    std::ofstream(house / name) << plt_text;
    return house / name;
  }
};

// The number of test clauses in a file: each starts a line with "test(".
std::size_t count_tests(const fs::path& plt) {
  std::ifstream in(plt);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line))
    if (line.rfind("test(", 0) == 0) ++n;
  return n;
}

std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(HouseTest, BundledThesisHouseTestsPassByDefault) {
  const std::size_t n = count_tests(kSource / "facts" / "thesis_house.plt");
  ASSERT_GE(n, 8u);
  Result r = hestia({"test"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(last_line(r.out), std::to_string(n) + " passed, 0 failed") << r.out;
  EXPECT_FALSE(has(r.out, ": failed:")) << r.out;
}

TEST_F(HouseTest, BundledAwsHouseTestsPassAgainstTheFactsBesideThem) {
  const fs::path plt = kSource / "examples" / "aws_small_house" / "house.plt";
  const std::size_t n = count_tests(plt);
  ASSERT_GE(n, 8u);
  Result r = hestia({"test", plt.string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(last_line(r.out), std::to_string(n) + " passed, 0 failed") << r.out;
  // The same tests found from --facts: the .plt files beside the facts.
  Result f = hestia({"test", "--facts", (kSource / "examples" / "aws_small_house").string()});
  EXPECT_EQ(f.code, 0) << f.out << f.err;
  EXPECT_EQ(last_line(f.out), std::to_string(n) + " passed, 0 failed") << f.out;
  // --facts takes one value: the file after it is the test file.
  Result both = hestia({"test", "--facts", (kSource / "examples" / "aws_small_house").string(), plt.string()});
  EXPECT_EQ(both.code, 0) << both.out << both.err;
  EXPECT_EQ(last_line(both.out), std::to_string(n) + " passed, 0 failed") << both.out;
}

TEST_F(HouseTest, TheAwsTestsFailAgainstTheThesisHouse) {
  // Run against the wrong house, the AWS tests must fail: they test facts.
  Result r = hestia({"test", (kSource / "examples" / "aws_small_house" / "house.plt").string(), "--facts",
                  (kSource / "facts" / "thesis_house.pl").string()});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "unknown door 'folding_door_01_001'")) << r.out;
}

TEST_F(HouseTest, TestsIgnoreAndNeverTouchTheRobotsState) {
  // The robot's durable state says door_one is closed; the house's tests
  // start from the facts alone (every room reachable from the kitchen),
  // and the state file is not changed by tests that close doors.
  Result close = hestia({"door", "close", "door_one"});
  ASSERT_EQ(close.code, 0) << close.err;
  // The default state is the house's own: one folder per house under
  // $XDG_DATA_HOME/hestia/houses (kb::StateStore::default_path).
  fs::path state;
  for (const auto& e : fs::directory_iterator(dir_ / "xdg" / "hestia" / "houses"))
    if (fs::exists(e.path() / "state.db")) state = e.path() / "state.db";
  ASSERT_TRUE(fs::exists(state));
  const std::string before = hestia::testing::slurp(state);
  const auto wal = fs::path(state.string() + "-wal");
  const std::string wal_before = fs::exists(wal) ? hestia::testing::slurp(wal) : "";
  Result r = hestia({"test"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(hestia::testing::slurp(state), before);
  EXPECT_EQ(fs::exists(wal) ? hestia::testing::slurp(wal) : "", wal_before);
  Result after = hestia({"state", "--json"});
  EXPECT_TRUE(has(after.out, "door_one")) << after.out;
  EXPECT_TRUE(has(after.out, "closed")) << after.out;
}

TEST_F(HouseTest, FailureShowsFileLineGoalAndExpectedAgainstGot) {
  const fs::path plt = house_with_tests(
      ":- begin_tests(routes).\n"
      "test(reachable) :- route(kitchen, bedroom, _).\n"
      "test(cheap, true(Cost =< 300)) :-\n"
      "    route(kitchen, bathroom, route(_, _, _, Cost)).\n"
      ":- end_tests(routes).\n");
  Result r = hestia({"test", plt.string()});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(has(r.out, plt.string() + ":2: passed: routes:reachable\n")) << r.out;
  EXPECT_TRUE(has(r.out, plt.string() + ":3: failed: routes:cheap\n")) << r.out;
  EXPECT_TRUE(has(r.out, "    goal: route(kitchen, bathroom, route(_, _, _, Cost))\n")) << r.out;
  EXPECT_TRUE(has(r.out, "    expected Cost =< 300, got Cost = 400\n")) << r.out;
  EXPECT_EQ(last_line(r.out), "1 passed, 1 failed");
}

TEST_F(HouseTest, JsonListsEveryTest) {
  const fs::path plt = house_with_tests(
      ":- begin_tests(u).\n"
      "test(ok) :- route(kitchen, bedroom, _).\n"
      "test(no_way, [door(door_four, closed), fail]) :- route(kitchen, bedroom, _).\n"
      "test(wrong, door(door_one, closed)) :- route(kitchen, bedroom, _).\n"
      ":- end_tests(u).\n");
  Result r = hestia({"test", plt.string(), "--json"});
  EXPECT_EQ(r.code, 1) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["tests"].size(), 3u) << r.out;
  EXPECT_EQ(j["passed"], 2);
  EXPECT_EQ(j["failed"], 1);
  for (const auto& t : j["tests"])
    for (const char* k : {"file", "line", "name", "status", "message"}) EXPECT_TRUE(t.contains(k)) << t;
  EXPECT_EQ(j["tests"][1]["name"], "no_way");
  EXPECT_EQ(j["tests"][1]["status"], "passed");
  EXPECT_EQ(j["tests"][2]["line"], 4);
  EXPECT_EQ(j["tests"][2]["status"], "failed");
  EXPECT_TRUE(has(j["tests"][2]["message"].get<std::string>(), "door door_one is closed")) << r.out;
}

TEST_F(HouseTest, OnlyRunsTheNamedUnitsAndTests) {
  Result unit = hestia({"test", "--only", "routes"});
  EXPECT_EQ(unit.code, 0) << unit.out << unit.err;
  EXPECT_TRUE(has(unit.out, ": passed: routes:kitchen_to_bathroom_cost")) << unit.out;
  EXPECT_FALSE(has(unit.out, "reachability:")) << unit.out;
  Result one = hestia({"test", "--only", "routes:kitchen_to_bathroom_cost", "--only",
                       "reachability:every_room_from_the_kitchen"});
  EXPECT_EQ(one.code, 0) << one.out << one.err;
  EXPECT_EQ(last_line(one.out), "2 passed, 0 failed") << one.out;
  // Each --only takes one value: a path after it is a PATH.
  Result path_after = hestia({"test", "--only", "routes", (kSource / "facts" / "thesis_house.plt").string()});
  EXPECT_EQ(path_after.code, 0) << path_after.out << path_after.err;
  EXPECT_FALSE(has(path_after.out, "reachability:")) << path_after.out;
  Result none = hestia({"test", "--only", "no_such_unit"});
  EXPECT_EQ(none.code, 1);
  EXPECT_TRUE(has(none.err, "no test matches --only")) << none.err;
}

TEST_F(HouseTest, HostileTestsAreStoppedReportedAndTheRunGoesOn) {
  const fs::path marker = dir_ / "pwned";
  const fs::path plt = house_with_tests(
      ":- begin_tests(hostile).\n"
      "test(read_a_file) :- open('/etc/passwd', read, _).\n"
      "test(write_a_file) :- open('" + marker.string() + "', write, S), close(S).\n"
      "test(shell) :- shell('touch " + marker.string() + "').\n"
      "test(halt) :- halt.\n"
      "test(catch_all_loop) :- catch((repeat, fail), _, (repeat, fail)).\n"
      "test(change_the_house) :- retract(room(kitchen)).\n"
      "test(still_running) :- route(kitchen, bedroom, _).\n"
      ":- end_tests(hostile).\n");
  Result r = hestia({"test", plt.string(), "--inferences", "500000"});
  ASSERT_TRUE(r.exited) << "killed by a signal: " << r.code;
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  for (const char* name : {"read_a_file", "write_a_file", "shell", "halt", "catch_all_loop", "change_the_house"})
    EXPECT_TRUE(has(r.out, std::string(": failed: hostile:") + name + "\n")) << name << "\n" << r.out;
  EXPECT_TRUE(has(r.out, "not allowed: open/3")) << r.out;
  EXPECT_TRUE(has(r.out, "stopped: it used more than 500,000 inferences")) << r.out;
  EXPECT_TRUE(has(r.out, ": passed: hostile:still_running\n")) << r.out;
  EXPECT_EQ(last_line(r.out), "1 passed, 6 failed");
  EXPECT_FALSE(fs::exists(marker));
  // The house is intact: its own tests still pass in a new run.
  Result again = hestia({"test"});
  EXPECT_EQ(again.code, 0) << again.out;
}

TEST_F(HouseTest, SlowLoopIsStoppedByTheTimeLimit) {
  const fs::path plt = house_with_tests(
      ":- begin_tests(slow).\n"
      "test(sleepy) :- repeat, sleep(0.01), fail.\n"
      ":- end_tests(slow).\n");
  Result r = hestia({"test", plt.string(), "--time-limit", "0.3"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "stopped: it ran over its time limit of 0.3 s")) << r.out;
}

TEST_F(HouseTest, SyntaxErrorIsLocatedAndTheFileIsNotRun) {
  const fs::path plt = house_with_tests(
      ":- begin_tests(u).\n"
      "test(ok) :- route(kitchen, bedroom, _).\n"
      "test(typo) :- route(kitchen, bedroom _).\n"
      ":- end_tests(u).\n");
  Result r = hestia({"test", plt.string()});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(has(r.out, plt.string() + ":3:37: error: syntax error: operator expected")) << r.out;
  EXPECT_FALSE(has(r.out, "passed: u:ok")) << r.out;
  EXPECT_TRUE(has(r.out, "1 file could not be loaded")) << r.out;
  EXPECT_EQ(last_line(r.out), "0 passed, 0 failed");
}

TEST_F(HouseTest, DirectivesAreRejectedAtTheirLineAndNeverRun) {
  const fs::path marker = dir_ / "pwned";
  const fs::path plt = house_with_tests(":- initialization(shell('touch " + marker.string() +
                                        "')).\n:- begin_tests(u).\ntest(t).\n:- end_tests(u).\n");
  Result r = hestia({"test", plt.string(), "--json"});
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  ASSERT_EQ(j["diagnostics"].size(), 1u) << r.out;
  EXPECT_EQ(j["diagnostics"][0]["line"], 1);
  EXPECT_EQ(j["diagnostics"][0]["col"], 1);
  EXPECT_EQ(j["diagnostics"][0]["code"], "directive");
  EXPECT_EQ(j["files_not_loaded"], 1);
  EXPECT_FALSE(fs::exists(marker));
}

TEST_F(HouseTest, BadPathsAndMissingFactsAreClearErrors) {
  Result missing = hestia({"test", (dir_ / "nope.plt").string()});
  EXPECT_EQ(missing.code, 1);
  EXPECT_TRUE(has(missing.err, "nope.plt: no such file or folder")) << missing.err;

  Result facts = hestia({"test", (kSource / "facts" / "thesis_house.pl").string()});
  EXPECT_EQ(facts.code, 1);
  EXPECT_TRUE(has(facts.err, "is not a house test file (.plt)")) << facts.err;

  fs::create_directories(dir_ / "lonely");
  std::ofstream(dir_ / "lonely" / "t.plt") << ":- begin_tests(u).\ntest(t).\n:- end_tests(u).\n";
  Result lonely = hestia({"test", (dir_ / "lonely" / "t.plt").string()});
  EXPECT_EQ(lonely.code, 1);
  EXPECT_TRUE(has(lonely.err, "no facts (.pl files) beside")) << lonely.err;
  EXPECT_TRUE(has(lonely.err, "give --facts")) << lonely.err;

  Result empty_house = hestia({"test", "--facts", (dir_ / "lonely").string()});
  EXPECT_EQ(empty_house.code, 1);
  EXPECT_TRUE(has(empty_house.err, "lonely: folder has no .pl facts files")) << empty_house.err;

  fs::create_directories(dir_ / "untested");
  fs::copy_file(kSource / "facts" / "thesis_house.pl", dir_ / "untested" / "house.pl");
  Result untested = hestia({"test", "--facts", (dir_ / "untested").string()});
  EXPECT_EQ(untested.code, 1);
  EXPECT_TRUE(has(untested.err, "no house test files (.plt) beside the facts")) << untested.err;
}

TEST_F(HouseTest, BrokenFactsAreReportedAndTheirTestsNotRun) {
  const fs::path plt = house_with_tests(":- begin_tests(u).\ntest(t).\n:- end_tests(u).\n");
  std::ofstream(plt.parent_path() / "thesis_house.pl", std::ios::app) << "room(garage\n";
  Result r = hestia({"test", plt.string()});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("thesis_house\\.pl:[0-9]+:[0-9]+: error: syntax error"))) << r.out;
  EXPECT_TRUE(has(r.err, "their tests were not run")) << r.err;
}

}  // namespace
