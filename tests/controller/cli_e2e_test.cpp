// End-to-end: run the real hestia binary as a user would and check exit
// code, stdout and stderr separately.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hestia/kb/state_store.hpp"
#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Result = hestia::testing::Run;
using hestia::testing::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hestia_e2e_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result hestia(std::vector<std::string> args) {
    Result r = hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_);
    if (!r.started) ADD_FAILURE() << "cannot start " << HESTIA_BIN;
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) {
    fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // A state file holding one hazard observed just now in the corridor, as
  // perception writes it.
  fs::path state_with_corridor_hazard(const std::string& id, const std::string& kind) {
    const fs::path db = dir_ / "state.db";
    hestia::kb::StateStore store(db);
    const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    store.put_hazard({id, kind, "corridor", hestia::kb::hazard::Circle{3.0, 0.0, 0.3}, 1.0, "test", now});
    return db;
  }

  fs::path dir_;
};

const std::vector<std::string> kKitchenBedroom = {
    "kitchen", "door_one", "interior_corridor_one", "corridor", "interior_corridor_two",
    "interior_corridor_three", "door_four", "bedroom"};

TEST_F(Cli, FactsTakesOneValueSoPositionalsAfterItStayPositionals) {
  // `--facts F ARG`: ARG is not a second facts path (CLI11 vectors would take it).
  Result r = hestia({"waypoints", "--facts", (fs::path(HESTIA_SOURCE_DIR) / "facts").string(), "kitchen", "bedroom"});
  EXPECT_EQ(r.code, 0) << r.err;
  Result two = hestia({"route", "kitchen", "bedroom", "--facts",
                       (fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl").string(), "--facts",
                       (fs::path(HESTIA_SOURCE_DIR) / "facts").string()});
  EXPECT_EQ(two.code, 0) << two.err;  // repeated: both paths (the same house, deduplicated)
}

TEST_F(Cli, RouteAvoidNodes) {
  // The corridor joins the two halves of the thesis house: no way round it.
  Result r = hestia({"route", "kitchen", "bedroom", "--avoid", "corridor"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("no route from kitchen to bedroom avoids corridor: every way passes through it"),
            std::string::npos)
      << r.err;
  // Avoiding the bathroom changes nothing for kitchen -> bedroom.
  Result ok = hestia({"route", "kitchen", "bedroom", "--avoid", "bathroom,door_three", "--json"});
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(json::parse(ok.out)["path"].get<std::vector<std::string>>(), kKitchenBedroom);
  Result bad = hestia({"route", "kitchen", "bedroom", "--avoid", "corridr"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("unknown node 'corridr'; did you mean corridor?"), std::string::npos) << bad.err;
}

TEST_F(Cli, RouteTextShowsEveryStep) {
  Result r = hestia({"route", "kitchen", "bedroom"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("kitchen -> bedroom: cost 700, 7 steps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("7. door_four"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cross the door"), std::string::npos);
  EXPECT_EQ(r.err, "");
}

TEST_F(Cli, RouteJsonIsExactlyOneObject) {
  Result r = hestia({"route", "kitchen", "bedroom", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);  // throws (fails the test) on trailing text
  EXPECT_EQ(j.size(), 8u);  // route_json(): distance and penalties too
  EXPECT_EQ(j["distance"], 700);
  EXPECT_EQ(j["penalties"], json::array());
  EXPECT_EQ(j["from"], "kitchen");
  EXPECT_EQ(j["to"], "bedroom");
  EXPECT_EQ(j["path"].get<std::vector<std::string>>(), kKitchenBedroom);
  EXPECT_EQ(j["actions"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"cd", "cd", "fc", "fc", "fc", "cd", "cd"}));
  EXPECT_EQ(j["directions"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"east", "east", "east", "east", "east", "south", "south"}));
  EXPECT_TRUE(j["cost"].is_number_integer());
  EXPECT_EQ(j["cost"], 700);
}

TEST_F(Cli, ReverseRouteFollowsExecutionResult44) {
  Result r = hestia({"route", "bedroom", "kitchen", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["directions"].get<std::vector<std::string>>(),
            (std::vector<std::string>{"north", "north", "west", "west", "west", "west", "west"}));
}

TEST_F(Cli, NoRouteExitsTwoWithBlockers) {
  Result r = hestia({"route", "living_room", "kitchen", "--closed", "door_one", "--json"});
  EXPECT_EQ(r.code, 2);
  json j = json::parse(r.out);
  // The one no-route object, as GET /api/v1/route answers it too.
  EXPECT_EQ(j, json::parse(R"({"error":"no_route","message":"no route from living_room to kitchen: blocked by door door_one; opening it gives a route",
      "from":"living_room","to":"kitchen","blocked_by":["door_one"]})"));
  EXPECT_NE(r.err.find("blocked by door door_one"), std::string::npos) << r.err;
}

// A spill (a hazard kind routes keep out of) in the corridor, the only way
// from the kitchen to the bedroom: the answer names it, not "not connected".
TEST_F(Cli, NoRouteBecauseOfAnObservedHazardNamesIt) {
  const fs::path db = state_with_corridor_hazard("wet", "spill");
  Result r = hestia({"route", "kitchen", "bedroom", "--state", db.string(), "--json"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(json::parse(r.out), json::parse(R"({"error":"no_route",
      "message":"no route from kitchen to bedroom: blocked by the hazard wet (spill) in corridor, which routes keep out of",
      "from":"kitchen","to":"bedroom","blocked_by":[],"hazards":[{"id":"wet","kind":"spill","room":"corridor"}]})"));
  Result t = hestia({"route", "kitchen", "bedroom", "--state", db.string()});
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.err.find("no route from kitchen to bedroom: blocked by the hazard wet (spill) in corridor"),
            std::string::npos)
      << t.err;
  EXPECT_EQ(t.err.find("not connected"), std::string::npos) << t.err;
}

// An obstacle (passed at a penalty) in the corridor: --json gives the
// breakdown as route_json(), the text says what the extra cost is for.
TEST_F(Cli, RoutePastAnObservedHazardShowsItsPenalty) {
  const fs::path db = state_with_corridor_hazard("basket", "obstacle");
  Result r = hestia({"route", "kitchen", "bedroom", "--state", db.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["cost"], 900);
  EXPECT_EQ(j["distance"], 700);
  EXPECT_EQ(j["penalties"], json::parse(R"([{"kind":"hazard","node":"corridor","hazard":"basket",
      "hazard_kind":"obstacle","cost":200}])"));
  Result t = hestia({"route", "kitchen", "bedroom", "--state", db.string()});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("kitchen -> bedroom: cost 900, 7 steps"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("cost 900: 700 distance + 200 for the hazard basket (obstacle) in corridor"),
            std::string::npos)
      << t.out;
}

TEST_F(Cli, ClosedListTakesCommas) {
  Result r = hestia({"route", "kitchen", "bedroom", "--closed", "door_two,door_four", "--json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(json::parse(r.out)["blocked_by"], json::parse(R"(["door_four"])"));
}

TEST_F(Cli, UnknownNodeSuggestsAndExitsOne) {
  Result r = hestia({"route", "kitchn", "bedroom"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown node 'kitchn'; did you mean kitchen?"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, UnknownNodeJson) {
  Result r = hestia({"route", "kitchen", "bedrom", "--json"});
  EXPECT_EQ(r.code, 1);
  json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "unknown_node");
  EXPECT_EQ(j["node"], "bedrom");
  EXPECT_EQ(j["suggestions"][0], "bedroom");
}

TEST_F(Cli, OptionMissingItsValueIsAnErrorNamingIt) {
  const std::string db = (dir_ / "x.db").string();
  Result r = hestia({"route", "kitchen", "bedroom", "--closed", "--state", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("hestia: error: --closed needs a value (got the option --state)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(db));  // nothing ran
  Result last = hestia({"route", "kitchen", "bedroom", "--closed"});
  EXPECT_EQ(last.code, 1);
  EXPECT_NE(last.err.find("hestia: error: --closed needs a value"), std::string::npos) << last.err;
  // Flags take no value, so a flag before another option is fine.
  EXPECT_EQ(hestia({"route", "kitchen", "bedroom", "--json", "--closed", "door_two"}).code, 0);
  // Nested subcommands are walked too; a negative number is a value.
  Result nested = hestia({"map", "octomap", "--pose", "-1,0,0,0,0,0", "--out", "--json"});
  EXPECT_EQ(nested.code, 1);
  EXPECT_NE(nested.err.find("hestia: error: --out needs a value (got the option --json)"), std::string::npos)
      << nested.err;
  // After `--` nothing is an option.
  Result dashdash = hestia({"route", "--closed", "door_two", "--", "kitchen", "bedroom"});
  EXPECT_EQ(dashdash.code, 0) << dashdash.err;
}

// --- the one error boundary (controller/app/shared/errors.hpp) -----------------

TEST_F(Cli, OptionMissingItsValueAnswersInJsonToo) {
  Result r = hestia({"route", "kitchen", "bedroom", "--closed", "--json"});
  EXPECT_EQ(r.code, 1);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "missing_value");
  EXPECT_EQ(j["option"], "--closed");
  EXPECT_EQ(j["message"], "--closed needs a value (got the option --json)");
  EXPECT_NE(r.err.find("hestia: `hestia route --help` shows the options"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownCommandSuggestsTheClosest) {
  Result r = hestia({"rout", "kitchen", "bedroom"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "hestia: error: unknown command 'rout'; did you mean 'route'?\n"
            "hestia: `hestia --help` lists the commands\n");
  Result far = hestia({"foo"});
  EXPECT_EQ(far.code, 1);
  EXPECT_NE(far.err.find("hestia: error: unknown command 'foo'\n"), std::string::npos) << far.err;  // nothing close
  Result js = hestia({"qeury", "true", "--json"});
  EXPECT_EQ(js.code, 1);
  const json j = json::parse(js.out);
  EXPECT_EQ(j["error"], "unknown_command");
  EXPECT_EQ(j["command"], "qeury");
  EXPECT_EQ(j["suggestions"], json::array({"query"}));
  // Under a command with subcommands too.
  Result sub = hestia({"map", "roms"});
  EXPECT_EQ(sub.code, 1);
  EXPECT_NE(sub.err.find("unknown command 'map roms'; did you mean 'map rooms'?"), std::string::npos) << sub.err;
}

TEST_F(Cli, BadChoiceNamesTheChoices) {
  Result r = hestia({"door", "shut", "door_one", "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("hestia: error: ACTION: 'shut' is not one of: open, close, unknown\n"
                       "hestia: `hestia door --help` shows the options"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("not in {"), std::string::npos) << r.err;  // CLI11's own words are gone
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "invalid_choice");
  EXPECT_EQ(j["choices"], json::array({"open", "close", "unknown"}));
  Result opt = hestia({"route", "kitchen", "bedroom", "--unknown-doors", "maybe"});
  EXPECT_NE(opt.err.find("--unknown-doors: 'maybe' is not one of: allow, forbid"), std::string::npos) << opt.err;
}

TEST_F(Cli, ExtraArgumentsMissingArgumentsAndBadNumbers) {
  Result extra = hestia({"route", "kitchen", "bedroom", "attic", "--json"});
  EXPECT_EQ(extra.code, 1);
  EXPECT_NE(extra.err.find("hestia: error: unexpected argument 'attic' for hestia route"), std::string::npos)
      << extra.err;
  EXPECT_EQ(json::parse(extra.out)["error"], "extra_arguments");
  Result option = hestia({"route", "kitchen", "bedroom", "--bogus"});
  EXPECT_NE(option.err.find("unknown option '--bogus' for hestia route"), std::string::npos) << option.err;
  Result missing = hestia({"route", "kitchen"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("hestia: error: hestia route needs TO (goal node, e.g. bedroom)"), std::string::npos)
      << missing.err;
  Result nan = hestia({"log", "--limit", "x"});
  EXPECT_EQ(nan.code, 1);
  EXPECT_NE(nan.err.find("hestia: error: --limit: 'x' is not a number\nhestia: `hestia log --help` shows the options"),
            std::string::npos)
      << nan.err;
  Result negative = hestia({"query", "true", "--time-limit", "-1", "--json"});
  EXPECT_EQ(negative.code, 1);
  EXPECT_EQ(json::parse(negative.out)["error"], "out_of_range");
  Result none = hestia({});
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("hestia: error: give a command"), std::string::npos) << none.err;
  // --help and --version still answer, exit 0.
  EXPECT_EQ(hestia({"--version"}).code, 0);
  Result help = hestia({"door", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("ACTION"), std::string::npos);
}

TEST_F(Cli, QueryLimitMessageIsForPeople) {
  Result t = hestia({"query", "length(L, N), N > 100000000", "--time-limit", "0.5", "--inferences", "100000000000",
                     "--json"});
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find("hestia: error: stopped after 0.5 s: the goal ran too long (time limit)\n"
                       "hestia: ask a narrower question, or raise the limit with --time-limit SECONDS"),
            std::string::npos)
      << t.err;
  const json j = json::parse(t.out);
  EXPECT_EQ(j["error"], "time_limit_exceeded");
  EXPECT_EQ(j["limit"], "time");
}

TEST_F(Cli, UnknownDoorInClosed) {
  Result r = hestia({"route", "kitchen", "bedroom", "--closed", "dor_one"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown door 'dor_one'; did you mean door_one"), std::string::npos) << r.err;
}

// The CLI and the console share one "did you mean" (kb::api::suggestions):
// people's names are suggested too, not only doors and nodes.
TEST_F(Cli, UnknownPersonGetsASuggestion) {
  Result r = hestia({"query", "person_location(anna, R, H)", "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown person 'anna'; did you mean ana?"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "unknown_person");
  EXPECT_EQ(j["suggestions"], json::array({"ana"}));
}

TEST_F(Cli, UsageErrorExitsOne) {
  EXPECT_EQ(hestia({"route", "kitchen"}).code, 1);
  EXPECT_EQ(hestia({"frobnicate"}).code, 1);
  EXPECT_EQ(hestia({}).code, 1);
  EXPECT_EQ(hestia({"route", "a", "b", "--unknown-doors", "sometimes"}).code, 1);
}

TEST_F(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"route", "query", "door", "state", "log", "waypoints"}) {
    Result r = hestia({sub, "--help"});
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << sub << ": " << r.out;
    EXPECT_NE(r.out.find("--facts"), std::string::npos) << sub;
  }
  Result top = hestia({"--help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("route"), std::string::npos);
  EXPECT_NE(top.out.find("query"), std::string::npos);
}

TEST_F(Cli, FactsFileWithSyntaxErrorGivesPosition) {
  fs::path f = write("bad.pl", "room(a).\nroom(b) room(c).\n");
  Result r = hestia({"route", "a", "b", "--facts", f.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(f.string() + ":2:8: error: syntax error"), std::string::npos) << r.err;
}

TEST_F(Cli, CheckTakesFactsAsEveryHouseCommandDoes) {
  fs::path bad = write("bad.pl", "room(a).\nroom(b) room(c).\n");
  fs::path bad2 = write("bad2.pl", "room(d) room(e).\n");
  Result opt = hestia({"check", "--facts", bad.string()});
  Result pos = hestia({"check", bad.string()});
  EXPECT_EQ(opt.code, 1);
  EXPECT_EQ(opt.out, pos.out);
  EXPECT_NE(opt.out.find(bad.string() + ":2:8: error: syntax error"), std::string::npos) << opt.out;
  EXPECT_NE(opt.err.find("1 file checked"), std::string::npos) << opt.err;
  // Both together: both are read.
  Result both = hestia({"check", bad.string(), "--facts", bad2.string()});
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.out.find(bad.string() + ":2:8:"), std::string::npos) << both.out;
  EXPECT_NE(both.out.find(bad2.string() + ":1:"), std::string::npos) << both.out;
  EXPECT_NE(both.err.find("2 files checked"), std::string::npos) << both.err;
}

TEST_F(Cli, FactsErrorsAllReportedInJson) {
  fs::path f = write("bad.pl", "room(a).\n:- shell('true').\nconnection(a, b, up, 1).\n");
  Result r = hestia({"route", "a", "a", "--facts", f.string(), "--json"});
  EXPECT_EQ(r.code, 1);
  json j = json::parse(r.out);
  EXPECT_EQ(j["error"], "invalid_facts");
  json errors = json::array();
  for (const auto& d : j["diagnostics"])
    if (d["severity"] == "error") errors.push_back(d);
  ASSERT_EQ(errors.size(), 2u) << r.out;
  EXPECT_EQ(errors[0]["line"], 2);
  EXPECT_EQ(errors[0]["code"], "directive");
  EXPECT_EQ(errors[1]["line"], 3);
  EXPECT_EQ(errors[1]["col"], 18);
  EXPECT_EQ(errors[1]["code"], "type");
}

TEST_F(Cli, FactsFolderAndRepeatedFacts) {
  fs::create_directories(dir_ / "house");
  write("house/1_nodes.pl", "room(a). room(b). door(d).\n");
  write("house/2_edges.pl", "connection(a, d, east, 5). connection(d, b, east, 7).\n");
  Result r = hestia({"route", "a", "b", "--facts", (dir_ / "house").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["cost"], 12);

  fs::path nodes = write("nodes.pl", "room(a). room(b). door(d).\n");
  fs::path edges = write("edges.pl", "connection(a, d, east, 1). connection(d, b, north, 1).\n");
  Result r2 = hestia({"route", "b", "a", "--facts", nodes.string(), "--facts", edges.string(), "--json"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(json::parse(r2.out)["directions"], json::parse(R"(["south","west"])"));
}

TEST_F(Cli, MissingFactsPath) {
  Result r = hestia({"route", "a", "b", "--facts", (dir_ / "nope.pl").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no such file or folder"), std::string::npos) << r.err;
}

TEST_F(Cli, HostileFactsFailFast) {
  std::string digits(1'000'000, '9');
  fs::path f = write("huge.pl", "room(a). room(b).\nconnection(a, b, east, " + digits + ").\n");
  Result r = hestia({"route", "a", "b", "--facts", f.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(":2:24: error:"), std::string::npos) << r.err.substr(0, 300);
  EXPECT_NE(r.err.find("[number_too_long]"), std::string::npos);

  std::string deep;
  for (int i = 0; i < 100'000; ++i) deep += "f(";
  deep += "a";
  for (int i = 0; i < 100'000; ++i) deep += ")";
  fs::path g = write("deep.pl", "room(" + deep + ").\n");
  Result r2 = hestia({"route", "a", "b", "--facts", g.string()});
  EXPECT_EQ(r2.code, 1);
  EXPECT_NE(r2.err.find("[clause_too_long]"), std::string::npos) << r2.err.substr(0, 300);
}

TEST_F(Cli, DoorCloseIsDurableAndRouteHonoursIt) {
  const std::string db = (dir_ / "state.db").string();
  Result c = hestia({"door", "close", "door_one", "--state", db, "--json"});
  ASSERT_EQ(c.code, 0) << c.err;
  json j = json::parse(c.out);
  EXPECT_EQ(j["door"], "door_one");
  EXPECT_EQ(j["state"], "closed");
  EXPECT_EQ(j["previous"], "open");
  EXPECT_EQ(j["seq"], 1);

  // A new process sees the stored state: the route is blocked.
  Result r = hestia({"route", "living_room", "kitchen", "--state", db, "--json"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(json::parse(r.out)["blocked_by"], json::parse(R"(["door_one"])"));

  Result o = hestia({"door", "open", "door_one", "--state", db});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("door_one: closed -> open"), std::string::npos) << o.out;
  EXPECT_EQ(hestia({"route", "living_room", "kitchen", "--state", db}).code, 0);
}

TEST_F(Cli, DoorDefaultStateFileUnderXdgDataHome) {
  ASSERT_EQ(hestia({"door", "unknown", "door_two"}).code, 0);
  // The default house's own file: houses/thesis_house-<hash>/state.db.
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir_ / "xdg" / "hestia" / "houses")) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].filename().string().rfind("thesis_house-", 0), 0u) << files[0];
  EXPECT_TRUE(fs::exists(files[0] / "state.db"));
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "hestia" / "state.db"));
  Result s = hestia({"state", "--json"});
  ASSERT_EQ(s.code, 0) << s.err;
  bool found = false;
  const json state = json::parse(s.out);
  for (const auto& d : state["doors"])
    if (d["door"] == "door_two") {
      found = true;
      EXPECT_EQ(d["state"], "unknown");
      EXPECT_EQ(d["source"], "cli");
    }
  EXPECT_TRUE(found) << s.out;
}

TEST_F(Cli, ReadOnlyCommandsDoNotCreateTheStateFile) {
  EXPECT_EQ(hestia({"route", "kitchen", "bedroom"}).code, 0);
  EXPECT_EQ(hestia({"state"}).code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "xdg" / "hestia"));
}

TEST_F(Cli, DoorUnknownNameWritesNothing) {
  const std::string db = (dir_ / "state.db").string();
  Result r = hestia({"door", "close", "dor_one", "--state", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown door 'dor_one'; did you mean door_one?"), std::string::npos) << r.err;
  Result log = hestia({"log", "--state", db, "--json"});
  EXPECT_EQ(json::parse(log.out), json::array());
  EXPECT_EQ(hestia({"door", "ajar", "door_one", "--state", db}).code, 1);
}

TEST_F(Cli, LogListsEveryChangeInOrder) {
  const std::string db = (dir_ / "state.db").string();
  for (const char* action : {"close", "open", "unknown"})
    ASSERT_EQ(hestia({"door", action, "door_three", "--state", db, "--source", "e2e"}).code, 0);
  Result r = hestia({"log", "--state", db, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["seq"], 1);
  EXPECT_EQ(j[2]["detail"]["state"], "unknown");
  EXPECT_EQ(j[2]["detail"]["previous"], "open");
  EXPECT_EQ(j[1]["detail"]["source"], "e2e");
  EXPECT_EQ(json::parse(hestia({"log", "--state", db, "--since", "1h", "--json"}).out).size(), 3u);
  EXPECT_EQ(json::parse(hestia({"log", "--state", db, "--since", "2999-01-01", "--json"}).out).size(), 0u);
  EXPECT_EQ(hestia({"log", "--state", db, "--since", "yesterday"}).code, 1);
  Result text = hestia({"log", "--state", db});
  EXPECT_NE(text.out.find("door_three"), std::string::npos);
}

TEST_F(Cli, LogLimitShowsTheNewestEntriesOldestFirst) {
  const std::string db = (dir_ / "state.db").string();
  for (const char* action : {"close", "open", "unknown"})
    ASSERT_EQ(hestia({"door", action, "door_three", "--state", db}).code, 0);
  Result r = hestia({"log", "--state", db, "--limit", "2", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["seq"], 2);
  EXPECT_EQ(j[1]["seq"], 3);
  EXPECT_EQ(j[1]["detail"]["state"], "unknown");
}

// Tables line up by what a terminal shows, not by bytes: in the house of
// accented names (salón, puerta_ñ, a source "técnico") every row's next
// column starts at the same display column (std::setw would put it one
// column early per accented letter).
TEST_F(Cli, TablesAlignByDisplayWidth) {
  using hestia::testing::display_column;
  using hestia::testing::lines_with;
  const std::string facts = (fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "unicode_house" / "house.pl").string();
  const std::string db = (dir_ / "state.db").string();
  const auto same_column = [](const std::vector<std::string>& rows, const std::vector<std::string>& cells) {
    ASSERT_EQ(rows.size(), cells.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_NE(rows[i].find(cells[i]), std::string::npos) << cells[i] << " in " << rows[i];
      EXPECT_EQ(display_column(rows[i], rows[i].find(cells[i])), display_column(rows[0], rows[0].find(cells[0])))
          << rows[i] << "\n" << rows[0];
    }
  };

  Result route = hestia({"route", "cocina", "baño", "--facts", facts, "--state", db});
  ASSERT_EQ(route.code, 0) << route.err;
  const auto steps = lines_with(route.out, " -> ");
  ASSERT_EQ(steps.size(), 5u) << route.out;  // the heading and four steps
  const std::vector<std::string> rows(steps.begin() + 1, steps.end());
  same_column(rows, {"east", "east", "east", "east"});
  same_column(rows, {"-> puerta_ñ", "-> salón", "-> puerta_b", "-> baño"});

  ASSERT_EQ(hestia({"door", "close", "puerta_ñ", "--source", "técnico", "--facts", facts, "--state", db}).code, 0);
  ASSERT_EQ(hestia({"door", "close", "puerta_b", "--source", "e2e", "--facts", facts, "--state", db}).code, 0);
  Result state = hestia({"state", "--facts", facts, "--state", db});
  ASSERT_EQ(state.code, 0) << state.err;
  const auto doors = lines_with(state.out, " closed ");
  ASSERT_EQ(doors.size(), 2u) << state.out;
  same_column(doors, {"closed", "closed"});
  // The time after the source column (with a fraction of a second or not).
  std::vector<std::string> times;
  for (const auto& d : doors) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(d, m, std::regex(R"(\d{4}-\d\d-\d\dT[0-9:.]+Z)"))) << d;
    times.push_back(m.str());
  }
  same_column(doors, times);

  Result log = hestia({"log", "--facts", facts, "--state", db});
  ASSERT_EQ(log.code, 0) << log.err;
  const auto events = lines_with(log.out, "#");
  ASSERT_EQ(events.size(), 2u) << log.out;
  same_column(events, {"{", "{"});  // the detail after the subject column
}

TEST_F(Cli, CorruptStateFileIsAnErrorNotAReset) {
  fs::path db = write("state.db", std::string(8192, 'x'));
  Result r = hestia({"route", "kitchen", "bedroom", "--state", db.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(db.string()), std::string::npos) << r.err;
  EXPECT_EQ(slurp(db), std::string(8192, 'x'));
  Result d = hestia({"door", "close", "door_one", "--state", db.string(), "--json"});
  EXPECT_EQ(d.code, 1);
  EXPECT_EQ(json::parse(d.out)["error"], "state_corrupt") << d.out;
}

TEST_F(Cli, StoredStateForRemovedDoorIsKeptAndReported) {
  // The state belongs to this house (one file per house); then the
  // caretaker removes door_y from the facts.
  const std::string db = (dir_ / "state.db").string();
  fs::path house = write("small.pl", "room(a). room(b). door(door_x). door(door_y). connection(a, door_x, east, 1).\n"
                                     "connection(door_x, b, east, 1). connection(a, door_y, north, 1).\n"
                                     "connection(door_y, b, north, 1).\n");
  ASSERT_EQ(hestia({"door", "close", "door_y", "--facts", house.string(), "--state", db}).code, 0);
  write("small.pl", "room(a). room(b). door(door_x). connection(a, door_x, east, 1).\n"
                    "connection(door_x, b, east, 1).\n");
  Result r = hestia({"route", "a", "b", "--facts", house.string(), "--state", db});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[not_replayed]"), std::string::npos) << r.err;
  Result log = hestia({"log", "--state", db, "--json"});
  EXPECT_EQ(json::parse(log.out).size(), 1u);
}

TEST_F(Cli, WaypointsJsonFacesTheNextPose) {
  Result r = hestia({"waypoints", "kitchen", "bathroom", "--format", "json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["frame_id"], "map");
  const json& p = j["poses"];
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0]["node"], "kitchen");
  EXPECT_DOUBLE_EQ(p[0]["x"].get<double>(), -2.0);
  EXPECT_DOUBLE_EQ(p[0]["yaw"].get<double>(), 0.0);                    // east, to door_one
  EXPECT_NEAR(p[2]["yaw"].get<double>(), -1.5707963267948966, 1e-12);  // south, to door_three
  EXPECT_DOUBLE_EQ(p[4]["yaw"].get<double>(), -1.5708);                // bathroom's own yaw
  const double z = p[2]["orientation"]["z"].get<double>(), w = p[2]["orientation"]["w"].get<double>();
  EXPECT_NEAR(z * z + w * w, 1.0, 1e-12);
  EXPECT_NEAR(2 * std::atan2(z, w), -1.5707963267948966, 1e-12);
}

TEST_F(Cli, WaypointsJsonFlagMeansFormatJsonAndDisagreementIsAnError) {
  Result flag = hestia({"waypoints", "kitchen", "bathroom", "--json"});
  Result format = hestia({"waypoints", "kitchen", "bathroom", "--format", "json"});
  ASSERT_EQ(flag.code, 0) << flag.err;
  EXPECT_EQ(flag.out, format.out);
  EXPECT_EQ(json::parse(flag.out)["poses"].size(), 5u);
  EXPECT_EQ(hestia({"waypoints", "kitchen", "bathroom", "--json", "--format", "json"}).out, format.out);
  Result clash = hestia({"waypoints", "kitchen", "bathroom", "--json", "--format", "yaml"});
  EXPECT_EQ(clash.code, 1);
  EXPECT_NE(clash.err.find("hestia: error: --json and --format yaml disagree; use one"), std::string::npos)
      << clash.err;
}

TEST_F(Cli, WaypointsYamlIsNav2Style) {
  Result r = hestia({"waypoints", "kitchen", "bedroom"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("frame_id: map\nwaypoints:\n  - node: kitchen\n    header: {frame_id: map}\n", 0), 0u)
      << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("orientation: {x: 0, y: 0, z:"), std::string::npos);
  EXPECT_NE(r.out.find("- node: bedroom"), std::string::npos);
}

TEST_F(Cli, WaypointsNoRouteAndMissingWaypoint) {
  EXPECT_EQ(hestia({"waypoints", "living_room", "kitchen", "--state", (dir_ / "s.db").string()}).code, 0);
  ASSERT_EQ(hestia({"door", "close", "door_one", "--state", (dir_ / "s.db").string()}).code, 0);
  EXPECT_EQ(hestia({"waypoints", "living_room", "kitchen", "--state", (dir_ / "s.db").string()}).code, 2);
  fs::path house = write("h.pl", "room(a). room(b). door(d). connection(a, d, east, 1). connection(d, b, east, 1).\n"
                                 "waypoint(a, 0, 0, 0). waypoint(d, 1, 0, 0).\n");
  Result r = hestia({"waypoints", "a", "b", "--facts", house.string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("node 'b' has no waypoint"), std::string::npos) << r.err;
}

TEST_F(Cli, QueryPrintsEveryBinding) {
  Result r = hestia({"query", "member(X, [a, b])"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "X = a.\nX = b.\n");
}

TEST_F(Cli, QueryJsonTypes) {
  Result r = hestia({"query", "X = [kitchen, 700, 1.5, \"text\"], Y = f(a)", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["X"], json::parse(R"(["kitchen", 700, 1.5, "text"])"));
  EXPECT_EQ(j[0]["Y"], json::parse(R"({"functor":"f","args":["a"]})"));
}

TEST_F(Cli, QueryRoute) {
  Result r = hestia({"query", "route(kitchen, bathroom, route(P, _, _, C))", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j[0]["C"], 400);
  EXPECT_EQ(j[0].size(), 2u) << "anonymous variables are not reported";
}

TEST_F(Cli, QueryNoSolutionExitsTwo) {
  Result r = hestia({"query", "route(living_room, kitchen, R, [closed([door_one])])"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "false.\n");
  Result j = hestia({"query", "fail", "--json"});
  EXPECT_EQ(j.code, 2);
  EXPECT_EQ(json::parse(j.out), json::array());
}

TEST_F(Cli, QueryHaltDoesNotExit) {
  Result r = hestia({"query", "halt"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("sandboxed"), std::string::npos) << r.err;
}

TEST_F(Cli, QueryCannotChangeFacts) {
  Result r = hestia({"query", "retract(house:room(kitchen))"});
  EXPECT_EQ(r.code, 1);
  Result s = hestia({"query", "closeDoor(door_one)"});
  EXPECT_EQ(s.code, 1);
  EXPECT_NE(s.err.find("change doors and facts through their commands"), std::string::npos);
}

TEST_F(Cli, QueryLimitsStopRunaway) {
  Result r = hestia({"query", "repeat, fail", "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(json::parse(r.out)["error"], "resource_error");
  Result t = hestia({"query", "length(L, N), N > 100000000", "--time-limit", "0.5", "--inferences", "100000000000"});
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find("--time-limit"), std::string::npos) << t.err;
}

TEST_F(Cli, QuerySyntaxError) {
  Result r = hestia({"query", "route(kitchen,"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("Syntax error"), std::string::npos) << r.err;
}

TEST_F(Cli, QueryHugeIntegerRefused) {
  Result r = hestia({"query", "X = " + std::string(100'000, '1')});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("resource"), std::string::npos) << r.err.substr(0, 300);
}

}  // namespace

namespace {

// Start-up: the rules come from the build's saved state when it is newer
// than every rule module, else from the sources (kb Engine::rules_state()).
class StartUp : public Cli {
 protected:
  Result hestia_env(std::vector<std::string> args, std::vector<std::string> env) {
    return hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_, "/dev/null", env);
  }
  static constexpr const char* kFromState = "current_prolog_flag(saved_program, true)";
};

TEST_F(StartUp, FreshStateIsUsedAndAnswersAsTheSources) {
  ASSERT_TRUE(fs::exists(HESTIA_RULES_STATE_FILE)) << "the build makes " << HESTIA_RULES_STATE_FILE;
  Result r = hestia({"query", kFromState});
  EXPECT_EQ(r.code, 0) << r.err;
  Result from_state = hestia({"route", "kitchen", "bedroom", "--json"});
  Result from_source = hestia_env({"route", "kitchen", "bedroom", "--json"}, {"HESTIA_RULES_STATE="});
  EXPECT_EQ(from_state.code, 0) << from_state.err;
  EXPECT_EQ(from_state.out, from_source.out);
  // Library predicates autoload from the state as from the sources.
  Result lib = hestia({"query", "aggregate_all(count, member(_, [a,b,c]), N)"});
  EXPECT_EQ(lib.out, "N = 3.\n") << lib.err;
}

TEST_F(StartUp, StateOlderThanARuleModuleIsIgnored) {
  ASSERT_TRUE(fs::exists(HESTIA_RULES_STATE_FILE));
  const fs::path old = dir_ / "old.prc";
  fs::copy_file(HESTIA_RULES_STATE_FILE, old);
  Result fresh = hestia_env({"query", kFromState}, {"HESTIA_RULES_STATE=" + old.string()});
  EXPECT_EQ(fresh.code, 0) << fresh.err;
  fs::last_write_time(old, fs::file_time_type::clock::now() - std::chrono::hours(24 * 365 * 30));
  Result stale = hestia_env({"query", kFromState}, {"HESTIA_RULES_STATE=" + old.string()});
  EXPECT_EQ(stale.code, 2) << "a stale state must not be loaded: " << stale.out << stale.err;
  Result route = hestia_env({"route", "kitchen", "bedroom"}, {"HESTIA_RULES_STATE=" + old.string()});
  EXPECT_EQ(route.code, 0) << route.err;
}

TEST_F(StartUp, HeavyCommandsRunInHestiaFull) {
  // `hestia map` needs OpenCV: the light binary hands it to hestia-full.
  Result r = hestia({"map", "--png", (dir_ / "house.png").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "house.png"));
  // Its --help needs nothing heavy and is answered by hestia itself.
  Result h = hestia({"plan", "--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--robot-radius"), std::string::npos) << h.out;
}

TEST_F(StartUp, MissingHestiaFullIsAClearError) {
  const fs::path alone = dir_ / "bin" / "hestia";
  fs::create_directories(alone.parent_path());
  fs::copy_file(HESTIA_BIN, alone);
  Result r = hestia::testing::run_program(alone.string(), {"map", "--png", (dir_ / "x.png").string()}, dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot start " + (dir_ / "bin" / "hestia-full").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("target hestia-full"), std::string::npos) << r.err;
  // Commands over the knowledge base alone still work without it, given
  // the data files: a lone copy of the binary has none of its own (no path
  // is compiled in; kb/resources.hpp), and says so.
  Result bare = hestia::testing::run_program(alone.string(), {"route", "kitchen", "bedroom"}, dir_);
  EXPECT_NE(bare.code, 0);
  EXPECT_NE(bare.err.find("data files (rule modules, houses) not found"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("set HESTIA_DATA_DIR"), std::string::npos) << bare.err;
  const fs::path source = HESTIA_SOURCE_DIR;
  Result ok = hestia::testing::run_program(
      alone.string(), {"route", "kitchen", "bedroom"}, dir_, "/dev/null",
      {"HESTIA_RULES_DIR=" + (source / "kb" / "prolog").string(), "HESTIA_FACTS_DIR=" + (source / "facts").string()});
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// `run` is heavy only with --png (the picture needs OpenCV): without it the
// light binary plays the script itself, so a lone copy of `hestia` runs
// it; with --png it is handed to hestia-full.
TEST_F(StartUp, RunNeedsHestiaFullOnlyForPng) {
  const fs::path alone = dir_ / "bin" / "hestia";
  fs::create_directories(alone.parent_path());
  fs::copy_file(HESTIA_BIN, alone);
  const fs::path source = HESTIA_SOURCE_DIR;
  const std::vector<std::string> env{"HESTIA_RULES_DIR=" + (source / "kb" / "prolog").string(),
                                     "HESTIA_FACTS_DIR=" + (source / "facts").string()};
  const std::string script = (source / "examples" / "scripts" / "thesis_morning.pl").string();
  Result run = hestia::testing::run_program(alone.string(), {"run", script}, dir_, "/dev/null", env);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("end: medication done"), std::string::npos) << run.out;
  Result png = hestia::testing::run_program(alone.string(), {"run", script, "--png", (dir_ / "r.png").string()}, dir_,
                                            "/dev/null", env);
  EXPECT_EQ(png.code, 1);
  EXPECT_NE(png.err.find("cannot start " + (dir_ / "bin" / "hestia-full").string()), std::string::npos) << png.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.png"));
}

}  // namespace

// hestia log prune (issue #15, "running for months"): the retention policy
// once, by age and by size, on a real state file.
class LogPrune : public Cli {
 protected:
  // `old` decisions 100 days ago, then `young` an hour ago.
  std::string state_with_events(int old, int young) {
    const fs::path db = dir_ / "state.db";
    hestia::kb::StateStore store(db);
    const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    for (int i = 0; i < old; ++i) store.append_event("decision", "old", R"({"n":1})", now - 100 * 86400.0 + i);
    for (int i = 0; i < young; ++i) store.append_event("decision", "young", R"({"n":2})", now - 3600.0 + i);
    return db.string();
  }
};

TEST_F(LogPrune, DefaultPolicyDeletesWhatIsOlderThan90DaysAndSeqsGoOn) {
  const std::string db = state_with_events(5, 3);
  Result r = hestia({"log", "prune", "--state", db, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json p = json::parse(r.out);
  EXPECT_EQ(p["by_age"], 5);
  EXPECT_EQ(p["by_size"], 0);
  EXPECT_EQ(p["through"], 5);
  EXPECT_EQ(p["oldest_kept"], 6);
  EXPECT_EQ(p["seq"], 9);
  EXPECT_LT(p["bytes_after"].get<int>(), p["bytes_before"].get<int>());
  const json log = json::parse(hestia({"log", "--state", db, "--json"}).out);
  ASSERT_EQ(log.size(), 4u);
  EXPECT_EQ(log[0]["seq"], 6);
  EXPECT_EQ(log[3]["kind"], "log_pruned");
  EXPECT_EQ(log[3]["detail"]["by_age"], 5);
  // Nothing more to do: nothing written.
  r = hestia({"log", "prune", "--state", db});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pruned 0 events"), std::string::npos) << r.out;
  // A shorter age, in text; then a change still gets the next seq.
  r = hestia({"log", "prune", "--older-than", "30m", "--state", db});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pruned 3 events (3 too old, 0 over the size limit)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from seq 9"), std::string::npos) << r.out;
  ASSERT_EQ(hestia({"door", "close", "door_one", "--state", db}).code, 0);
  const json after = json::parse(hestia({"log", "--state", db, "--json"}).out);
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.back()["seq"], 11);
}

TEST_F(LogPrune, MaxSizeDeletesTheOldestUntilTheLogFits) {
  const std::string db = state_with_events(0, 40);
  // Each record: "decision" (8) + "young" (5) + {"n":2} (7) + 16 = 36 bytes.
  Result r = hestia({"log", "prune", "--older-than", "none", "--max-size", "360B", "--state", db, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json p = json::parse(r.out);
  EXPECT_EQ(p["bytes_before"], 40 * 36);
  EXPECT_EQ(p["by_size"], 30);
  EXPECT_EQ(p["bytes_after"], 360);
  EXPECT_EQ(p["oldest_kept"], 31);
}

TEST_F(LogPrune, BadPolicyIsAnErrorNamingTheOption) {
  const std::string db = state_with_events(1, 1);
  Result r = hestia({"log", "prune", "--older-than", "yesterday", "--state", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--older-than"), std::string::npos) << r.err;
  r = hestia({"log", "prune", "--max-size", "12XB", "--state", db, "--json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("unknown unit 'xb'"), std::string::npos) << r.out << r.err;
  r = hestia({"log", "prune", "--older-than", "2999-01-01", "--state", db});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not in the past"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(hestia({"log", "--state", db, "--json"}).out).size(), 2u);  // nothing deleted
}
