// The corpus of broken caretaker files, tests/data/facts/broken/: the real
// hestia binary checks each NN_name.pl and must report exactly the
// diagnostics listed in NN_name.expected (`LINE SEVERITY CODE` per line, in
// the order they are printed), with the right exit code and without
// crashing. One test case per file, named after it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_hestia.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCorpus = fs::path(HESTIA_SOURCE_DIR) / "tests" / "data" / "facts" / "broken";

// Corpus files with directives that would create this file if they were
// ever run (they name it in their text).
const fs::path kPwnedMarker = "/tmp/hestia_corpus_pwned";

// Codes found while reading one file, before the house is put together:
// they do not depend on the other files checked with it.
const std::set<std::string> kFileLocalCodes = {
    "syntax", "directive", "declaration", "rule", "not_a_fact", "variable", "unknown_predicate", "type",
    "name_too_long", "number_too_long", "clause_too_long", "file_too_large", "unreadable", "no_file",
    "too_many_errors", "yaw_range", "task_script"};

using Result = hestia::testing::Run;
using hestia::testing::slurp;

// A per-test scratch folder for the captured stdout and stderr.
fs::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  fs::path dir = fs::temp_directory_path() / ("hestia_corpus_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(dir);
  return dir;
}

// Runs hestia with args; stdout and stderr go to files in dir, no shell.
Result hestia(std::vector<std::string> args, const fs::path& dir) {
  return hestia::testing::run_program(HESTIA_BIN, std::move(args), dir);
}

// One diagnostic as the .expected files write it.
std::string triple(const json& d) {
  return std::to_string(d["line"].get<long long>()) + " " + d["severity"].get<std::string>() + " " +
         d["code"].get<std::string>();
}

// The lines of an .expected file; a malformed line fails the test.
std::vector<std::string> read_expected(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  if (!in) {
    ADD_FAILURE() << "cannot read " << p;
    return lines;
  }
  static const std::regex kLine(R"(([0-9]+) (error|warning|note) ([a-z0-9_]+))");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!std::regex_match(line, kLine))
      ADD_FAILURE() << p.filename().string() << ":" << n << ": not `LINE SEVERITY CODE`: \"" << line << "\"";
    lines.push_back(line);
  }
  return lines;
}

bool has_error(const std::vector<std::string>& expected) {
  return std::any_of(expected.begin(), expected.end(),
                     [](const std::string& e) { return e.find(" error ") != std::string::npos; });
}

// A fresh Prolog variable's name leaking into a message: _123 or _G123
// (not door_1, which is a name).
bool has_variable_name(const std::string& message) {
  static const std::regex kVar(R"((^|[^A-Za-z0-9_])_G?[0-9]+)");
  return std::regex_search(message, kVar);
}

// Parses hestia's stdout as one JSON list of well-formed diagnostics;
// returns an empty list (and fails the test) if it is not.
json diagnostics(const Result& r) {
  json list = json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  if (list.is_discarded() || !list.is_array()) {
    ADD_FAILURE() << "stdout is not one JSON list; stdout: " << r.out.substr(0, 500)
                  << "\nstderr: " << r.err.substr(0, 500);
    return json::array();
  }
  for (const auto& d : list) {
    const bool ok = d.is_object() && d.size() == 6 && d.value("file", json()).is_string() &&
                    d.value("line", json()).is_number_integer() &&
                    d.value("col", json()).is_number_integer() && d.value("severity", json()).is_string() &&
                    d.value("code", json()).is_string() && d.value("message", json()).is_string() &&
                    (d["severity"] == "error" || d["severity"] == "warning" || d["severity"] == "note") &&
                    d["line"] >= 0 &&
                    d["col"] >= 0;
    if (!ok) {
      ADD_FAILURE() << "malformed diagnostic: " << d.dump();
      return json::array();
    }
  }
  return list;
}

// Every stem NN_name with an NN_name.pl in the corpus, sorted.
std::vector<std::string> corpus_stems() {
  std::vector<std::string> stems;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kCorpus, ec))
    if (e.is_regular_file() && e.path().extension() == ".pl") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  return stems;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class FactsCorpus : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { dir_ = scratch_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(FactsCorpus, Check) {
  const fs::path file = kCorpus / (GetParam() + ".pl");
  const std::vector<std::string> expected = read_expected(kCorpus / (GetParam() + ".expected"));

  const Result r = hestia({"check", file.string(), "--json"}, dir_);
  ASSERT_TRUE(r.started) << "cannot start " << HESTIA_BIN;
  ASSERT_TRUE(r.exited) << "hestia check was killed: status " << r.code
                        << "; stderr: " << r.err.substr(0, 500);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << "exit code " << r.code << "; stderr: " << r.err.substr(0, 500);

  const json list = diagnostics(r);
  std::vector<std::string> got;
  std::string shown;  // every diagnostic in full, for failure messages
  for (const auto& d : list) {
    got.push_back(triple(d));
    shown += "\n  " + d.dump();
  }
  EXPECT_EQ(got, expected) << "diagnostics of " << file.filename().string() << ":" << shown
                           << "\nstderr: " << r.err.substr(0, 500);
  EXPECT_EQ(r.code, has_error(expected) ? 1 : 0) << shown;

  for (const auto& d : list) {
    const std::string message = d["message"].get<std::string>();
    EXPECT_EQ(d["file"], file.string()) << d.dump();
    EXPECT_FALSE(message.empty()) << d.dump();
    EXPECT_FALSE(has_variable_name(message)) << "a Prolog variable name in the message: " << d.dump();
  }

  // Without --json: the same diagnostics as `file:line:col: severity:
  // message [code]` lines (`file: severity: ...` for the file as a whole,
  // line 0), and the same exit code.
  const Result t = hestia({"check", file.string()}, dir_);
  ASSERT_TRUE(t.started && t.exited) << "hestia check (text) was killed: status " << t.code;
  EXPECT_EQ(t.code, r.code);
  std::string text;
  for (const auto& d : list)
    text += d["file"].get<std::string>() +
            (d["line"] == 0 ? std::string()
                            : ":" + std::to_string(d["line"].get<long long>()) + ":" +
                                  std::to_string(d["col"].get<long long>())) +
            ": " + d["severity"].get<std::string>() + ": " + d["message"].get<std::string>() + " [" +
            d["code"].get<std::string>() + "]\n";
  EXPECT_EQ(t.out, text) << "the text output differs from --json";
}

INSTANTIATE_TEST_SUITE_P(Broken, FactsCorpus, ::testing::ValuesIn(corpus_stems()), test_name);

class FactsCorpusFolder : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FactsCorpusFolder, EveryFileHasItsExpectedSidecar) {
  const auto stems = corpus_stems();
  EXPECT_GE(stems.size(), 35u) << "corpus folder " << kCorpus;
  std::set<std::string> pl(stems.begin(), stems.end());
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kCorpus, ec)) {
    if (e.path().extension() == ".expected") {
      EXPECT_TRUE(pl.count(e.path().stem().string())) << e.path() << " has no .pl file";
    }
  }
  for (const auto& s : stems) {
    EXPECT_TRUE(fs::exists(kCorpus / (s + ".expected"))) << s << ".pl has no .expected file";
    EXPECT_TRUE(std::regex_match(s, std::regex("[0-9][0-9]_[a-z0-9_]+"))) << s << ": name it NN_short_name";
    EXPECT_LT(fs::file_size(kCorpus / (s + ".pl")), 200'000u) << s;
  }
}

// Checking the folder checks all its files as one house: files add facts
// to each other (duplicates, reachability), but what is found while reading
// a file is the same, and every broken file is reported.
TEST_F(FactsCorpusFolder, FolderArgumentReportsEveryFile) {
  const Result r = hestia({"check", kCorpus.string(), "--json"}, dir_);
  ASSERT_TRUE(r.started) << "cannot start " << HESTIA_BIN;
  ASSERT_TRUE(r.exited) << "killed: status " << r.code << "; stderr: " << r.err.substr(0, 500);
  EXPECT_EQ(r.code, 1) << r.err.substr(0, 500);
  const json list = diagnostics(r);

  std::map<std::string, std::vector<std::string>> local;  // file -> file-local triples
  std::map<std::string, std::size_t> count;
  std::string previous_file;
  long long previous_line = -1;
  std::set<std::string> known;
  for (const auto& s : corpus_stems()) known.insert((kCorpus / (s + ".pl")).string());
  for (const auto& d : list) {
    const std::string f = d["file"].get<std::string>();
    EXPECT_TRUE(known.count(f)) << "diagnostic for a file not in the corpus: " << d.dump();
    EXPECT_FALSE(d["message"].get<std::string>().empty()) << d.dump();
    EXPECT_FALSE(has_variable_name(d["message"].get<std::string>())) << d.dump();
    // File order: by file, then by line within a file.
    const long long line = d["line"].get<long long>();
    EXPECT_TRUE(f > previous_file || (f == previous_file && line >= previous_line))
        << "out of order: " << d.dump() << " after " << previous_file << ":" << previous_line;
    previous_file = f;
    previous_line = line;
    ++count[f];
    if (kFileLocalCodes.count(d["code"].get<std::string>())) local[f].push_back(triple(d));
  }

  for (const auto& s : corpus_stems()) {
    const std::string f = (kCorpus / (s + ".pl")).string();
    const auto expected = read_expected(kCorpus / (s + ".expected"));
    if (!expected.empty()) {
      EXPECT_GT(count[f], 0u) << s << ".pl: nothing reported when checking the folder";
    }
    std::vector<std::string> want;
    for (const auto& e : expected)
      if (kFileLocalCodes.count(e.substr(e.rfind(' ') + 1))) want.push_back(e);
    EXPECT_EQ(local[f], want) << s << ".pl: the diagnostics found reading it differ in the folder check";
  }
}

// `hestia check` and the house of any command, on files a new user gives.
class CheckFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    house_ = dir_ / "house";
    fs::create_directories(house_);
    fs::copy_file(kThesis, house_ / "thesis_house.pl");
  }
  void TearDown() override { fs::remove_all(dir_); }
  const fs::path kThesis = fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl";
  fs::path dir_, house_;
};

// The same file given twice (as is, through its folder, a symlink or
// another relative path) is read once: no duplicate warnings.
TEST_F(CheckFiles, SameFileTwiceIsReadOnce) {
  const fs::path file = house_ / "thesis_house.pl";
  const fs::path link = dir_ / "link.pl";
  fs::create_symlink(file, link);
  const fs::path roundabout = house_ / ".." / "house" / "." / "thesis_house.pl";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"check", file.string(), file.string()},
        std::vector<std::string>{"check", file.string(), house_.string()},
        std::vector<std::string>{"check", link.string(), roundabout.string(), house_.string()}}) {
    const Result r = hestia(args, dir_);
    ASSERT_TRUE(r.started && r.exited) << args[1];
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.out, "") << args[1] << " " << args[2];
    EXPECT_EQ(r.err, "1 file checked: 0 errors, 0 warnings\n") << args[1] << " " << args[2];
  }
}

// A task script among a house's files is skipped with a note, by check
// and by any command that loads the house from the folder.
TEST_F(CheckFiles, TaskScriptInFolderIsSkippedWithANote) {
  const fs::path script = house_ / "morning.pl";
  fs::copy_file(fs::path(HESTIA_SOURCE_DIR) / "examples" / "scripts" / "thesis_morning.pl", script);
  const std::string note = script.string() +
                           ": note: a task script, not house facts; skipped \u2014 run it with `hestia run " +
                           script.string() + "` [task_script]\n";
  const Result c = hestia({"check", house_.string()}, dir_);
  ASSERT_TRUE(c.started && c.exited);
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_EQ(c.out, note);
  EXPECT_NE(c.err.find("0 errors, 0 warnings, 1 note"), std::string::npos) << c.err;

  // A note is a note in --json too, not a warning.
  const Result j = hestia({"check", house_.string(), "--json"}, dir_);
  ASSERT_TRUE(j.started && j.exited);
  EXPECT_EQ(j.code, 0) << j.out << j.err;
  const auto list = nlohmann::json::parse(j.out);
  ASSERT_EQ(list.size(), 1u) << j.out;
  EXPECT_EQ(list[0]["severity"], "note");
  EXPECT_EQ(list[0]["code"], "task_script");

  const Result r = hestia({"route", "kitchen", "bedroom", "--facts", house_.string()}, dir_);
  ASSERT_TRUE(r.started && r.exited);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find(note), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("bedroom"), std::string::npos) << r.out;
}

// The bundled houses hold no connection whose direction their waypoints
// contradict (nor any other warning).
TEST_F(CheckFiles, BundledHousesAreClean) {
  for (const fs::path& f : {kThesis, fs::path(HESTIA_SOURCE_DIR) / "examples" / "aws_small_house" / "house.pl"}) {
    const Result r = hestia({"check", f.string()}, dir_);
    ASSERT_TRUE(r.started && r.exited);
    EXPECT_EQ(r.code, 0) << f;
    EXPECT_EQ(r.out, "") << f;
  }
}

// The directives in the corpus would create a marker file if they ran.
TEST_F(FactsCorpusFolder, DirectivesAreNeverRun) {
  std::vector<fs::path> files;
  for (const auto& s : corpus_stems()) {
    const fs::path f = kCorpus / (s + ".pl");
    if (slurp(f).find(kPwnedMarker.string()) != std::string::npos) files.push_back(f);
  }
  ASSERT_GE(files.size(), 2u) << "the corpus should hold directives that name " << kPwnedMarker;
  std::error_code ec;
  fs::remove(kPwnedMarker, ec);
  ASSERT_FALSE(fs::exists(kPwnedMarker)) << "cannot remove " << kPwnedMarker;
  for (const auto& f : files) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"check", f.string()},
          std::vector<std::string>{"route", "kitchen", "bedroom", "--facts", f.string()}}) {
      const Result r = hestia(args, dir_);
      ASSERT_TRUE(r.started && r.exited) << f;
      EXPECT_EQ(r.code, 1) << args[0] << " " << f.filename().string() << ": " << r.err.substr(0, 300);
      EXPECT_FALSE(fs::exists(kPwnedMarker))
          << args[0] << " " << f.filename().string() << " ran its directive";
    }
  }
}

}  // namespace
