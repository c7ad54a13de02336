// End-to-end tests of `hestia console`: the real binary driven through
// stdin (scripts and pipes), through a pseudo-terminal (line editing,
// completion, history, `;`), and with the hostile-input catalogue in
// tests/data/console/hostile.txt.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hestia/kb/state_store.hpp"
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

using hestia::testing::slurp;

std::vector<std::string> env_for(const fs::path& dir, bool no_color = false) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string_view v(*e);
    if (v.starts_with("XDG_DATA_HOME=") || v.starts_with("NO_COLOR=") || v.starts_with("TERM=")) continue;
    env.emplace_back(v);
  }
  env.push_back("XDG_DATA_HOME=" + (dir / "xdg").string());
  env.push_back("TERM=xterm");
  if (no_color) env.push_back("NO_COLOR=1");
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& xs) {
  std::vector<char*> p;
  for (auto& x : xs) p.push_back(x.data());
  p.push_back(nullptr);
  return p;
}

struct ConsoleRun {
  int code = -1;  // exit code, or 128 + signal
  std::string out, err;
  double seconds = 0;
  std::vector<json> objects() const {  // --json: one object per line
    std::vector<json> v;
    std::istringstream s(out);
    for (std::string line; std::getline(s, line);)
      if (!line.empty()) v.push_back(json::parse(line));
    return v;
  }
};

class Console : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hestia_console_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> base_args(std::vector<std::string> extra) {
    std::vector<std::string> a{HESTIA_BIN, "console", "--state", (dir_ / "state.db").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  // Runs the console with `input` as its stdin (a file: not a terminal).
  ConsoleRun console(const std::string& input, std::vector<std::string> extra = {}) {
    const fs::path in = dir_ / "stdin";
    std::ofstream(in, std::ios::binary) << input;
    auto args = base_args(std::move(extra));
    args.erase(args.begin());  // run_program puts the binary first
    ConsoleRun r;
    const auto t0 = Clock::now();
    const hestia::testing::Run run = hestia::testing::run_program(HESTIA_BIN, std::move(args), dir_, in);
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!run.started) {
      ADD_FAILURE() << "cannot start " << HESTIA_BIN;
      return r;
    }
    r.code = run.code;
    r.out = run.out;
    r.err = run.err;
    return r;
  }

  fs::path dir_;
};

json without_seconds(json j) {
  j.erase("seconds");
  return j;
}

// --- scripts ------------------------------------------------------------------

TEST_F(Console, NoPromptOrBannerWhenStdinIsNotATerminal) {
  ConsoleRun r = console("member(X,\n  [a, b]).\nfail.\ntrue.\nX = f(Y, \"s\", [1, 2.5]).\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("X = a ;\nX = b.\nfalse.\ntrue.\nX = f(")) << r.out;
  EXPECT_EQ(r.out.find("hestia>"), std::string::npos);
  EXPECT_EQ(r.err, "");
}

TEST_F(Console, HelpListsEveryCommandWithAnExample) {
  ConsoleRun r = console("help\n", {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto objs = r.objects();
  ASSERT_EQ(objs.size(), 1u);
  std::vector<std::string> names;
  for (const auto& c : objs[0]["commands"]) {
    names.push_back(c["name"]);
    EXPECT_FALSE(c["example"].get<std::string>().empty());
  }
  for (const char* n : {"help", "route", "why", "doors", "open", "close", "hazards", "people", "check", "reload",
                        "quit"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  ConsoleRun t = console("help\n");
  EXPECT_NE(t.out.find("e.g. why living_room kitchen"), std::string::npos) << t.out;
}

TEST_F(Console, OneJsonObjectPerCommand) {
  ConsoleRun r = console("route kitchen bedroom\ndoors\nhazards\npeople\ncheck\nroute(kitchen, bathroom, route(P, _, _, C)).\nquit\n",
                  {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto o = r.objects();
  ASSERT_EQ(o.size(), 7u) << r.out;
  EXPECT_EQ(o[0]["command"], "route");
  EXPECT_EQ(o[0]["cost"], 700);
  EXPECT_EQ(o[0]["distance"], 700);  // route_json(), as `hestia route --json`
  EXPECT_EQ(o[0]["penalties"], nlohmann::json::array());
  EXPECT_EQ(o[0]["path"].size(), 8u);
  EXPECT_EQ(o[1]["doors"].size(), 4u);
  EXPECT_EQ(o[1]["doors"][0]["door"], "door_four");
  EXPECT_EQ(o[2]["hazards"].size(), 2u);
  EXPECT_EQ(o[3]["people"][0]["person"], "ana");
  EXPECT_EQ(o[4]["command"], "check");
  EXPECT_EQ(o[5]["solutions"][0]["C"], 400);
  EXPECT_EQ(o[6]["command"], "quit");
  for (const auto& j : o) EXPECT_TRUE(j["ok"].get<bool>()) << j;
}

// door_four, on the only way to the bedroom, in state unknown: the route
// costs more, and `why` says what for and what to do.
TEST_F(Console, WhyExplainsTheCostOfAnUnknownDoor) {
  const auto set = hestia::testing::run_program(
      HESTIA_BIN, {"door", "unknown", "door_four", "--state", (dir_ / "state.db").string()}, dir_);
  ASSERT_EQ(set.code, 0) << set.err;
  ConsoleRun t = console("why kitchen bedroom\n");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("bedroom can be reached from kitchen: cost 800: 700 distance + 100 for door_four, whose "
                       "state is unknown; `open door_four` if it is open"),
            std::string::npos)
      << t.out;
  ConsoleRun j = console("why kitchen bedroom\n", {"--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  auto o = j.objects();
  ASSERT_EQ(o.size(), 1u) << j.out;
  EXPECT_EQ(o[0]["cost"], 800);
  EXPECT_EQ(o[0]["distance"], 700);
  EXPECT_EQ(o[0]["penalties"], json::parse(R"([{"kind":"unknown_door","node":"door_four","cost":100}])"));
}

// A spill (routes keep out of it) in the corridor: `why` names the hazard,
// not doors, and does not call the rooms unconnected.
TEST_F(Console, WhyNamesTheHazardInTheWay) {
  {
    hestia::kb::StateStore store(dir_ / "state.db");
    const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    store.put_hazard({"wet", "spill", "corridor", hestia::kb::hazard::Circle{3.0, 0.0, 0.3}, 1.0, "test", now});
  }
  ConsoleRun t = console("why kitchen bedroom\n");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("no route from kitchen to bedroom: blocked by the hazard wet (spill) in corridor"),
            std::string::npos)
      << t.out;
  EXPECT_EQ(t.out.find("not connected"), std::string::npos) << t.out;
  ConsoleRun j = console("why kitchen bedroom\nroute kitchen bedroom\n", {"--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  auto o = j.objects();
  ASSERT_EQ(o.size(), 2u) << j.out;
  EXPECT_EQ(o[0]["reachable"], false);
  EXPECT_EQ(o[0]["hazards"], json::parse(R"([{"id":"wet","kind":"spill","room":"corridor"}])"));
  EXPECT_EQ(o[1]["found"], false);
  EXPECT_EQ(o[1]["hazards"][0]["id"], "wet");
}

TEST_F(Console, CloseWhyOpenPersistThroughTheStateStore) {
  ConsoleRun r = console("close door_one\nroute living_room kitchen\nwhy living_room kitchen\n", {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto o = r.objects();
  ASSERT_EQ(o.size(), 3u) << r.out;
  EXPECT_EQ(o[0]["state"], "closed");
  EXPECT_EQ(o[1]["found"], false);
  EXPECT_EQ(o[1]["blocked_by"], json::parse(R"(["door_one"])"));
  EXPECT_EQ(o[2]["reachable"], false);
  EXPECT_EQ(o[2]["blocking"][0]["door"], "door_one");
  EXPECT_EQ(o[2]["blocking"][0]["source"], "console");
  EXPECT_EQ(o[2]["fixes"][0]["open"], json::parse(R"(["door_one"])"));
  EXPECT_EQ(o[2]["fixes"][0]["cost"], 600);
  // A fix's route is the one route object (route_json), as `hestia route --json`.
  for (const char* key : {"from", "to", "path", "actions", "directions", "distance", "penalties"})
    EXPECT_TRUE(o[2]["fixes"][0].contains(key)) << key << " missing: " << o[2];

  // A new session sees the stored state; text output is aligned.
  ConsoleRun d = console("doors\nwhy living_room kitchen\nopen door_one\nwhy living_room kitchen\n");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("door_one    closed   console  20"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("fix: open door_one -> a route of cost 600"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("nothing blocks it"), std::string::npos) << d.out;
  EXPECT_EQ(d.out.find("\033["), std::string::npos) << "colour on a pipe";
  ConsoleRun e = console("doors\n", {"--json"});
  EXPECT_EQ(e.objects()[0]["doors"][1]["state"], "open");
}

TEST_F(Console, TestRunsTheHouseTestsAndLeavesTheSessionsStateAlone) {
  // door_one closed in this session: the house's tests still start from the
  // facts alone, and afterwards the door is still closed.
  ConsoleRun r = console("close door_one\ntest\nroute(kitchen, bedroom, _).\ndoors\n", {"--json"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  auto o = r.objects();
  ASSERT_EQ(o.size(), 4u) << r.out;
  EXPECT_EQ(o[1]["command"], "test");
  EXPECT_EQ(o[1]["ok"], true);
  EXPECT_GE(o[1]["passed"].get<int>(), 8) << o[1];
  EXPECT_EQ(o[1]["failed"], 0) << o[1];
  EXPECT_EQ(o[2]["solutions"].size(), 0u) << o[2];  // still no route with door_one closed
  bool still_closed = false;
  for (const auto& d : o[3]["doors"])
    if (d["door"] == "door_one") still_closed = d["state"] == "closed";
  EXPECT_TRUE(still_closed) << o[3];

  // A failing test file named on the line: the command fails, the run goes on.
  std::ofstream(dir_ / "bad.plt") << ":- begin_tests(u).\ntest(t, fail) :- route(kitchen, bedroom, _).\n"
                                     ":- end_tests(u).\n";
  ConsoleRun f = console("open door_one\ntest " + (dir_ / "bad.plt").string() + "\nroute kitchen bedroom\n");
  EXPECT_EQ(f.code, 1) << f.out;
  EXPECT_NE(f.out.find("bad.plt:2: failed: u:t"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("0 passed, 1 failed"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("kitchen -> bedroom: cost 700"), std::string::npos) << f.out;
}

TEST_F(Console, ExitCodeIsOneIfAnyCommandFailed) {
  EXPECT_EQ(console("route kitchen bedroom\nfail.\nroute living_room kitchen\n").code, 0);
  ConsoleRun r = console("route kitchen bedroom\nfrobnicate\nroute kitchen bedroom\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
  EXPECT_EQ(console("route kitchn bedroom\n").code, 1);
  EXPECT_EQ(console("member(X, [a,\n").code, 1);  // input ends inside a goal
}

TEST_F(Console, UnknownNamesGetSuggestions) {
  ConsoleRun r = console("route kitchn bedroom\nclose door_on\n", {"--json"});
  auto o = r.objects();
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0]["error"], "unknown_node");
  EXPECT_EQ(o[0]["suggestions"][0], "kitchen");
  EXPECT_EQ(o[1]["error"], "unknown_door");
  EXPECT_EQ(o[1]["suggestions"][0], "door_one");
}

TEST_F(Console, UnknownPredicateGetsTheHouseTestsSuggestion) {
  ConsoleRun r = console("rout(kitchen, bedroom, R).\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("hestia: error: unknown predicate rout/3; did you mean route/3?"), std::string::npos) << r.err;
  ConsoleRun j = console("rout(kitchen, bedroom, R).\nroute(kitchen, bedroom).\n", {"--json"});
  auto o = j.objects();
  ASSERT_EQ(o.size(), 2u) << j.out;
  EXPECT_EQ(o[0]["error"], "unknown_predicate") << o[0];
  EXPECT_NE(o[0]["message"].get<std::string>().find("did you mean route/3?"), std::string::npos) << o[0];
  EXPECT_NE(o[1]["message"].get<std::string>().find("unknown predicate route/2, but route/"),
            std::string::npos)
      << o[1];
}

TEST_F(Console, HelpExamplesUseTheLoadedHousesNames) {
  const std::string aws = (fs::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house").string();
  ConsoleRun r = console("help\nroute kitchen\n", {"--facts", aws});
  EXPECT_EQ(r.code, 1) << r.err;  // the usage error
  for (const char* e : {"e.g. route bedroom kitchen", "e.g. why living_room bedroom", "e.g. open folding_door_01_001",
                        "e.g. close folding_door_01_001", "e.g. route(bedroom, kitchen, R)."})
    EXPECT_NE(r.out.find(e), std::string::npos) << e << "\n" << r.out;
  for (const char* thesis : {"door_one", "bathroom", "corridor"})
    EXPECT_EQ(r.out.find(thesis), std::string::npos) << thesis << "\n" << r.out;
  EXPECT_NE(r.err.find("usage: route FROM TO   e.g. route bedroom kitchen"), std::string::npos) << r.err;
  // Each example of the house's names runs there.
  ConsoleRun x = console("route bedroom kitchen\nwhy living_room bedroom\nroute(bedroom, kitchen, R).\n",
                         {"--json", "--facts", aws});
  ASSERT_EQ(x.code, 0) << x.err;
  for (const auto& o : x.objects()) EXPECT_TRUE(o["ok"].get<bool>()) << o;
  ConsoleRun j = console("help\n", {"--json", "--facts", aws});
  bool found = false;
  const auto objs = j.objects();
  ASSERT_EQ(objs.size(), 1u) << j.out;
  for (const auto& c : objs[0]["commands"])
    if (c["name"] == "open") found = c["example"] == "open folding_door_01_001";
  EXPECT_TRUE(found) << j.out;
}

TEST_F(Console, ReloadKeepsTheOldFactsWhenAnEditIsBad) {
  const fs::path house = dir_ / "house.pl";
  fs::copy_file(fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl", house);
  // `check` and `reload` re-read the file; a script cannot edit it between
  // commands, so the bad edit comes first and a good reload after it.
  ConsoleRun good = console("reload\nroute kitchen bedroom\n", {"--json", "--facts", house.string()});
  ASSERT_EQ(good.code, 0) << good.err;
  EXPECT_EQ(good.objects()[0]["ok"], true);

  // Drive a pipe: edit the file while the console runs.
  int to_child[2], from_child[2];
  ASSERT_EQ(pipe(to_child), 0);
  ASSERT_EQ(pipe(from_child), 0);
  auto args = base_args({"--json", "--facts", house.string()});
  auto argv = pointers(args);
  auto env = env_for(dir_);
  auto envp = pointers(env);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, to_child[0], 0);
  posix_spawn_file_actions_adddup2(&fa, from_child[1], 1);
  posix_spawn_file_actions_addclose(&fa, to_child[1]);
  posix_spawn_file_actions_addclose(&fa, from_child[0]);
  posix_spawn_file_actions_addopen(&fa, 2, (dir_ / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HESTIA_BIN, &fa, nullptr, argv.data(), envp.data()), 0);
  posix_spawn_file_actions_destroy(&fa);
  close(to_child[0]);
  close(from_child[1]);
  FILE* in = fdopen(to_child[1], "w");
  FILE* out = fdopen(from_child[0], "r");
  auto ask = [&](const std::string& line) {
    fputs((line + "\n").c_str(), in);
    fflush(in);
    char buf[65536];
    if (!fgets(buf, sizeof buf, out)) return json();
    return json::parse(buf);
  };
  const json before = without_seconds(ask("route kitchen bedroom"));
  EXPECT_EQ(before["cost"], 700);
  std::ofstream(house, std::ios::app) << "\nconnection(kitchen, nowhere_room, east, 10).\nroom(.\n";
  const json bad = ask("reload");
  EXPECT_EQ(bad["ok"], false);
  EXPECT_EQ(bad["error"], "invalid_facts");
  EXPECT_FALSE(bad["diagnostics"].empty());
  const json chk = ask("check");
  EXPECT_EQ(chk["ok"], false);
  EXPECT_EQ(without_seconds(ask("route kitchen bedroom")), before);
  fclose(in);
  fclose(out);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

// --- limits -------------------------------------------------------------------

TEST_F(Console, CatchAllLoopsAreStoppedByTheTimeLimit) {
  // Inferences high enough that time is the limit that acts.
  for (const char* g : {"repeat, catch((repeat, fail), _, true), fail.", "catch((repeat, fail), _, (repeat, fail)).",
                        "catch(catch((repeat, fail), _, (repeat, fail)), _, (repeat, fail))."}) {
    ConsoleRun r = console(std::string(g) + "\nroute kitchen bedroom\n",
                    {"--json", "--time-limit", "1", "--inferences", "1000000000000"});
    auto o = r.objects();
    ASSERT_EQ(o.size(), 2u) << g << "\n" << r.out << r.err;
    EXPECT_EQ(o[0]["error"], "time_limit_exceeded") << g;
    EXPECT_LE(o[0]["seconds"].get<double>(), 1.5) << g;
    EXPECT_GE(o[0]["seconds"].get<double>(), 0.9) << g;
    EXPECT_EQ(o[1]["cost"], 700);
    EXPECT_EQ(r.code, 1);
  }
}

TEST_F(Console, LimitMessagesAreForPeople) {
  ConsoleRun r = console("repeat, fail.\nlength(L, N), N > 100000000.\n",
                         {"--time-limit", "0.5", "--inferences", "1000000"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("hestia: error: stopped after 1,000,000 inferences: the goal did too much work (inference "
                       "limit)\nhestia: ask a narrower question, or start the console with a higher --inferences"),
            std::string::npos)
      << r.err;
  ConsoleRun t = console("length(L, N), N > 100000000.\n", {"--json", "--time-limit", "0.5", "--inferences",
                                                             "1000000000000"});
  auto o = t.objects();
  ASSERT_EQ(o.size(), 1u) << t.out;
  EXPECT_EQ(o[0]["error"], "time_limit_exceeded");
  EXPECT_EQ(o[0]["message"], "stopped after 0.5 s: the goal ran too long (time limit)");
  EXPECT_EQ(o[0]["hint"], "ask a narrower question, or start the console with a higher --time-limit");
  EXPECT_EQ(t.err.find("limited_call"), std::string::npos) << t.err;
}

TEST_F(Console, InferenceLimitHoldsEvenWhenCaught) {
  ConsoleRun r = console("catch(repeat, _, true), fail.\n", {"--json", "--inferences", "100000"});
  auto o = r.objects();
  ASSERT_EQ(o.size(), 1u) << r.out;
  EXPECT_EQ(o[0]["error"], "resource_error");
}

// --- the hostile catalogue ------------------------------------------------------

struct Hostile {
  std::string expect, input;
  int line;
};

// gtest prints a parameter with this (else as raw bytes).
void PrintTo(const Hostile& h, std::ostream* os) { *os << "line " << h.line << ": " << h.input.substr(0, 60); }

std::vector<Hostile> catalogue() {
  std::ifstream f(fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "console" / "hostile.txt");
  std::vector<Hostile> v;
  int n = 0;
  for (std::string line; std::getline(f, line);) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.find(' ');
    Hostile h{line.substr(0, sp), line.substr(sp + 1), n};
    for (std::size_t p; (p = h.input.find("\\n")) != std::string::npos;) h.input.replace(p, 2, "\n");
    v.push_back(std::move(h));
  }
  return v;
}

TEST(ConsoleCatalogue, HasAtLeastFiftyInputs) { EXPECT_GE(catalogue().size(), 50u); }

constexpr double kTimeLimit = 1.0;

void check_outcome(const Hostile& h, const json& o) {
  SCOPED_TRACE("hostile.txt:" + std::to_string(h.line) + ": " + h.input.substr(0, 80));
  const std::string err = o.value("error", "");
  const bool is_limit = err == "time_limit_exceeded" || err == "resource_error";
  if (h.expect == "refused") {
    EXPECT_FALSE(o["ok"].get<bool>()) << o;
    EXPECT_NE(err, "time_limit_exceeded") << o;
  } else if (h.expect == "limit") {
    EXPECT_FALSE(o["ok"].get<bool>()) << o;
    EXPECT_TRUE(is_limit) << o;
  } else if (h.expect == "failed") {
    EXPECT_FALSE(o["ok"].get<bool>()) << o;
  } else {
    EXPECT_EQ(h.expect, "survives");
  }
  EXPECT_LE(o["seconds"].get<double>(), kTimeLimit + 0.5) << o;
}

class HostileInput : public Console, public ::testing::WithParamInterface<Hostile> {};

TEST_P(HostileInput, IsRejectedOrStoppedAndChangesNothing) {
  const Hostile& h = GetParam();
  const std::string probe = "route kitchen bedroom\nroute living_room bathroom\ndoors\n";
  ConsoleRun r = console(probe + h.input + "\n" + probe, {"--json", "--time-limit", "1"});
  ASSERT_LT(r.code, 128) << "killed by a signal";
  auto o = r.objects();
  ASSERT_EQ(o.size(), 7u) << r.out << r.err;
  check_outcome(h, o[3]);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(without_seconds(o[i]), without_seconds(o[4 + i]));
  EXPECT_EQ(r.code, h.expect == "survives" ? r.code : 1);
  EXPECT_LT(r.seconds, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, HostileInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Hostile>& i) {
                           return "line" + std::to_string(i.param.line);
                         });

TEST_F(Console, WholeCatalogueInOneSession) {
  const auto cat = catalogue();
  std::string input = "route kitchen bedroom\n";
  for (const auto& h : cat) input += h.input + "\n";
  input += "route kitchen bedroom\n";
  ConsoleRun r = console(input, {"--json", "--time-limit", "1"});
  ASSERT_EQ(r.code, 1) << r.err;
  auto o = r.objects();
  ASSERT_EQ(o.size(), cat.size() + 2) << r.err;
  for (std::size_t i = 0; i < cat.size(); ++i) check_outcome(cat[i], o[i + 1]);
  EXPECT_EQ(without_seconds(o.front()), without_seconds(o.back()));
}

// --- a pseudo-terminal ------------------------------------------------------------

class Pty {
 public:
  Pty(std::vector<std::string> args, std::vector<std::string> env) {
    auto argv = pointers(args);
    auto envp = pointers(env);
    winsize ws{};
    ws.ws_row = 40;
    ws.ws_col = 200;
    pid_ = forkpty(&fd_, nullptr, nullptr, &ws);
    if (pid_ == 0) {
      execve(argv[0], argv.data(), envp.data());
      _exit(127);
    }
  }
  ~Pty() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return pid_ > 0; }
  // libedit flushes terminal input when it sets up the line after printing
  // its prompt: give it a moment so that typed keys are not lost.
  void send(const std::string& s) {
    usleep(150000);
    if (write(fd_, s.data(), s.size()) != static_cast<ssize_t>(s.size())) ADD_FAILURE() << "write to pty";
  }
  // Reads until `what` appears after `from` in the output, or timeout.
  bool wait_for(const std::string& what, double seconds = 10) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      if (seen_.find(what, mark_) != std::string::npos) {
        mark_ = seen_.find(what, mark_) + what.size();
        return true;
      }
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) > 0) {
        char buf[4096];
        const ssize_t n = read(fd_, buf, sizeof buf);
        if (n <= 0) break;
        seen_.append(buf, static_cast<std::size_t>(n));
      }
    }
    return false;
  }
  int wait_exit() {
    int status = 0;
    for (int i = 0; i < 1000; ++i) {  // up to 10 s
      char buf[4096];
      pollfd p{fd_, POLLIN, 0};
      ssize_t n = 0;
      if (poll(&p, 1, 10) > 0) {
        n = read(fd_, buf, sizeof buf);
        if (n > 0) seen_.append(buf, static_cast<std::size_t>(n));
      }
      if (n <= 0) usleep(10000);  // a hung-up pty polls ready at once
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    }
    return -1;
  }
  // Types `keys`, then waits for `answer` (if any) and for the next prompt.
  bool answers(const std::string& keys, const std::string& answer = {}, double seconds = 10) {
    send(keys);
    return (answer.empty() || wait_for(answer, seconds)) && wait_for("hestia> ", seconds);
  }
  const std::string& seen() const { return seen_; }

 private:
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string seen_;
  std::size_t mark_ = 0;
};

// The entries of a libedit history file (blanks are written as \\040,
// line breaks inside an entry as \\012).
std::vector<std::string> history_entries(const fs::path& file) {
  std::vector<std::string> v;
  std::istringstream in(slurp(file));
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("_HiStOrY_V2_")) continue;
    for (const auto& [code, c] : {std::pair<const char*, const char*>{"\\040", " "}, {"\\012", "\n"}})
      for (std::size_t p; (p = line.find(code)) != std::string::npos;) line.replace(p, 4, c);
    v.push_back(line);
  }
  return v;
}

TEST_F(Console, TerminalCompletesCommandsAndNamesAndKeepsHistory) {
  const fs::path hist = dir_ / "history";
  Pty t(base_args({"--history", hist.string()}), env_for(dir_, true));
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  EXPECT_NE(t.seen().find("help"), std::string::npos);  // the banner
  t.send("rou\t kitch\t bedr\t\r");  // completion of a command, then of node names
  ASSERT_TRUE(t.wait_for("kitchen -> bedroom: cost 700")) << t.seen();
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  t.send("member(X,\r");
  ASSERT_TRUE(t.wait_for("|    ")) << t.seen();  // continuation prompt
  t.send("[a, b, c]).\r");
  ASSERT_TRUE(t.wait_for("X = a ")) << t.seen();
  t.send(";");
  ASSERT_TRUE(t.wait_for("X = b ")) << t.seen();
  t.send("\r");  // Enter: stop
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  EXPECT_EQ(t.seen().find("X = c"), std::string::npos) << t.seen();
  t.send("member(X, [a, b]).\r");  // the last solution ends with `.` unasked
  ASSERT_TRUE(t.wait_for("X = a ")) << t.seen();
  t.send(";");
  ASSERT_TRUE(t.wait_for("X = b.")) << t.seen();
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  EXPECT_EQ(t.seen().find("\033[31m"), std::string::npos) << "NO_COLOR is set";
  t.send("quit\r");
  EXPECT_EQ(t.wait_exit(), 0) << t.seen();
  // libedit's history file encodes blanks as \040.
  std::string h;
  {
    std::string raw = slurp(hist);
    for (std::size_t p; (p = raw.find("\\040")) != std::string::npos;) raw.replace(p, 4, " ");
    for (char c : raw)
      if (!(c == ' ' && !h.empty() && h.back() == ' ')) h += c;
  }
  EXPECT_NE(h.find("route kitchen bedroom"), std::string::npos) << h;
  EXPECT_NE(h.find("quit"), std::string::npos) << h;

  // The history is there in the next session: Up recalls the last line.
  Pty u(base_args({"--history", hist.string()}), env_for(dir_, true));
  ASSERT_TRUE(u.wait_for("hestia> ")) << u.seen();
  u.send("\033[A\033[A\033[A\033[A\033[A\r");  // Up five times: the route line
  EXPECT_TRUE(u.wait_for("kitchen -> bedroom: cost 700")) << u.seen();
}

TEST_F(Console, TerminalColoursOnlyWithoutNoColor) {
  Pty t(base_args({"--history", (dir_ / "h").string()}), env_for(dir_, false));
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  t.send("close door_one\r");
  EXPECT_TRUE(t.wait_for("\033[31mclosed\033[0m")) << t.seen();
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  t.send("rout\003");  // Ctrl-C drops the line; the console goes on
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  t.send("doors\r");
  ASSERT_TRUE(t.wait_for("door_two")) << t.seen();
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  t.send("\004");  // Ctrl-D
  EXPECT_EQ(t.wait_exit(), 0) << t.seen();
}

TEST_F(Console, TerminalCompletesPredicateNames) {
  Pty t(base_args({"--history", (dir_ / "h").string()}), env_for(dir_, true));
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  // The first word: route_bl -> route_blockers( (no blank after the bracket).
  ASSERT_TRUE(t.answers("route_bl\tkitchen, bedroom, B).\r", "B = [].")) << t.seen();
  // Inside a goal, after `(` and `,`: reacha -> reachable(, then a node name.
  ASSERT_TRUE(t.answers("X = 1,reacha\tkitch\t, Ts), length(Ts, N).\r", "N = 12.")) << t.seen();
  // rou is route(, route_blockers(, route_poses(: it completes to route.
  ASSERT_TRUE(t.answers("findall(C,rou\t(kitchen, bathroom, route(_, _, _, C)), Cs).\r", "Cs = [400]")) << t.seen();
  // On a goal's continuation line too.
  t.send("findall(D,\r");
  ASSERT_TRUE(t.wait_for("|    ")) << t.seen();
  ASSERT_TRUE(t.answers("house:door(D), Ds), reacha\tkitch\t, Ns).\r", "Ns = [bathroom,")) << t.seen();
  t.send("quit\r");
  EXPECT_EQ(t.wait_exit(), 0) << t.seen();
}

TEST_F(Console, TerminalMultiLineGoalIsOneHistoryEntry) {
  const fs::path hist = dir_ / "history";
  {
    Pty t(base_args({"--history", hist.string()}), env_for(dir_, true));
    ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
    t.send("member(X,\r");
    ASSERT_TRUE(t.wait_for("|    ")) << t.seen();
    t.send("  [a, b]\r");
    ASSERT_TRUE(t.wait_for("|    ")) << t.seen();
    t.send(").\r");
    ASSERT_TRUE(t.wait_for("X = a ")) << t.seen();
    ASSERT_TRUE(t.answers("\r")) << t.seen();
    t.send("atom_length('a\r");  // a line break inside quotes is kept
    ASSERT_TRUE(t.wait_for("|    ")) << t.seen();
    ASSERT_TRUE(t.answers("b', N).\r", "N = 3.")) << t.seen();
    ASSERT_TRUE(t.answers("doors\r", "door_two")) << t.seen();
    t.send("\004");
    EXPECT_EQ(t.wait_exit(), 0) << t.seen();
  }
  EXPECT_EQ(history_entries(hist), (std::vector<std::string>{"member(X, [a, b] ).", "atom_length('a\nb', N).",
                                                              "doors"}));
  // Up three times recalls the whole first goal as one line, run at once
  // (no continuation prompt).
  Pty u(base_args({"--history", hist.string()}), env_for(dir_, true));
  ASSERT_TRUE(u.wait_for("hestia> ")) << u.seen();
  u.send("\033[A\033[A\033[A\r");
  ASSERT_TRUE(u.wait_for("X = a ")) << u.seen();
  EXPECT_EQ(u.seen().find("|    "), std::string::npos) << u.seen();
  ASSERT_TRUE(u.answers("\r")) << u.seen();
  u.send("quit\r");
  EXPECT_EQ(u.wait_exit(), 0) << u.seen();
}

TEST_F(Console, TerminalCtrlCInterruptsTheGoalAndReturnsToThePrompt) {
  // Limits far away: only Ctrl-C stops these goals.
  Pty t(base_args({"--history", (dir_ / "h").string(), "--time-limit", "120", "--inferences", "1000000000000"}),
        env_for(dir_, true));
  ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
  for (const char* goal : {"repeat, fail.", "catch((repeat, fail), _, (repeat, fail)).",
                           "between(1, inf, X), X < 0."}) {
    SCOPED_TRACE(goal);
    t.send(std::string(goal) + "\r");
    usleep(500000);  // the goal is running
    const auto t0 = Clock::now();
    t.send("\003");
    ASSERT_TRUE(t.wait_for("interrupted", 5)) << t.seen();
    ASSERT_TRUE(t.wait_for("hestia> ", 5)) << t.seen();
    // 0.15 s of the send's own pause, then the stop itself.
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.5);
    // The session goes on, unchanged.
    ASSERT_TRUE(t.answers("route kitchen bedroom\r", "kitchen -> bedroom: cost 700")) << t.seen();
  }
  // Ctrl-C while an answer waits for `;` stops there, as Enter does.
  t.send("member(X, [a, b]).\r");
  ASSERT_TRUE(t.wait_for("X = a ")) << t.seen();
  ASSERT_TRUE(t.answers("\003")) << t.seen();
  EXPECT_EQ(t.seen().find("X = b"), std::string::npos) << t.seen();
  // Ctrl-C at the prompt drops the line; a second one says how to leave.
  ASSERT_TRUE(t.answers("rout\003")) << t.seen();
  ASSERT_TRUE(t.answers("\003", "`quit` or Ctrl-D leaves the console")) << t.seen();
  t.send("member(X, [a, b]).\r");  // goals run as before
  ASSERT_TRUE(t.wait_for("X = a ")) << t.seen();
  ASSERT_TRUE(t.answers(";", "X = b.")) << t.seen();
  t.send("quit\r");
  EXPECT_EQ(t.wait_exit(), 0) << t.seen();  // an interrupted goal is no failure of the session
}

TEST_F(Console, TerminalSessionExitsZeroAfterErrors) {
  for (const char* leave : {"quit\r", "\004"}) {
    SCOPED_TRACE(leave);
    Pty t(base_args({"--history", (dir_ / "h").string(), "--time-limit", "0.5"}), env_for(dir_, true));
    ASSERT_TRUE(t.wait_for("hestia> ")) << t.seen();
    ASSERT_TRUE(t.answers("frobnicate\r", "unknown command 'frobnicate'")) << t.seen();
    ASSERT_TRUE(t.answers("repeat, fail.\r", "hestia: error: ")) << t.seen();  // a limit
    ASSERT_TRUE(t.answers("route kitchn bedroom\r", "did you mean kitchen?")) << t.seen();
    t.send(leave);
    EXPECT_EQ(t.wait_exit(), 0) << t.seen();
  }
  // On a pipe the same lines still end with exit code 1 (scripts see failures).
  EXPECT_EQ(console("frobnicate\nquit\n").code, 1);
}

// The console's JSON speaks the vocabulary of the commands
// (docs/json.md): a hazard is the object of `hestia hazards --json`, its
// shape structured, and every time is ISO 8601 UTC.
TEST_F(Console, HazardsDoorsAndPeopleUseTheOneJsonVocabulary) {
  {
    hestia::kb::StateStore store(dir_ / "state.db");
    store.put_hazard({"wet", "spill", "corridor", hestia::kb::hazard::Circle{3.0, 0.0, 0.3}, 0.75, "test",
                      1797411600.5});  // 2026-12-16T09:00:00.5Z
    store.set_door({"door_one", "closed", "test", 1797411600.0});
    store.record_sighting({"ana", "bedroom", 1797411660.0, "test"});
  }
  ConsoleRun r = console("hazards\ndoors\npeople\n", {"--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto o = r.objects();
  ASSERT_EQ(o.size(), 3u) << r.out;
  json wet, stove;
  for (const auto& h : o[0]["hazards"]) {
    if (h["id"] == "wet") wet = h;
    if (h["id"] == "stove") stove = h;
  }
  EXPECT_EQ(wet, json::parse(R"({"id":"wet","kind":"spill","room":"corridor","origin":"observed","source":"test",
      "shape":"circle","center":[3.0,0.0],"radius":0.3,"confidence":0.75,"time":"2026-12-16T09:00:00.5Z"})"))
      << r.out;
  EXPECT_EQ(stove, json::parse(R"({"id":"stove","kind":"stove","room":"kitchen","origin":"marked","source":"facts",
      "shape":"circle","center":[-3.4,2.0],"radius":0.45,"confidence":1.0,"time":null})"))
      << r.out;
  for (const auto& d : o[1]["doors"])
    EXPECT_EQ(d["time"], d["door"] == "door_one" ? json("2026-12-16T09:00:00Z") : json(nullptr)) << d;
  for (const auto& p : o[2]["people"]) {
    if (p["person"] == "ana") {
      EXPECT_EQ(p["how"], json::parse(R"({"seen":"2026-12-16T09:01:00Z"})")) << p;
    }
  }
}

}  // namespace
