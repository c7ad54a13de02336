// hestia::kb::resources(): how a binary finds the rules, their saved
// state, the houses and the examples with no path compiled in
// (resources.hpp). The lookup runs on real folders made in a temp dir; the
// last test checks what this build tree's own binaries find.
#include "hestia/kb/resources.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hestia/kb/engine.hpp"

namespace hestia::kb {
namespace {

namespace fs = std::filesystem;

class ResourcesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "hestia_resources_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    root_ = tmpl;
  }
  void TearDown() override { fs::remove_all(root_); }

  // A file with `text`, its folders made first.
  fs::path put(const fs::path& rel, const std::string& text = "") {
    const fs::path p = root_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  // The message of the Error that find_resources throws.
  std::string error_of(const fs::path& exe, const std::string& data_dir = "") {
    try {
      find_resources(exe, data_dir);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "find_resources did not throw";
    return {};
  }
  std::string marker(const std::string& rules_line) {
    return "# a comment\n" + rules_line + "\nrules_state=/b/kb/hestia-rules.prc\nfacts=/s/facts\nexamples=/s/examples\n";
  }

  fs::path root_;
};

TEST_F(ResourcesTest, DataDirOverrideIsTheInstalledLayout) {
  put("data/prolog/hestia.pl");
  const auto r = find_resources("/nowhere/bin/hestia", (root_ / "data").string());
  EXPECT_EQ(r.rules, root_ / "data" / "prolog");
  EXPECT_EQ(r.rules_state, root_ / "data" / "hestia-rules.prc");
  EXPECT_EQ(r.facts, root_ / "data" / "facts");
  EXPECT_EQ(r.examples, root_ / "data" / "examples");
  EXPECT_EQ(r.people_cohort, root_ / "data" / "people" / "cohort");
  EXPECT_EQ(r.people_model, root_ / "data" / "people" / "model");
  EXPECT_EQ(r.origin, "$HESTIA_DATA_DIR");
}

TEST_F(ResourcesTest, DataDirWithoutRulesIsAnErrorNotAFallThrough) {
  put("usr/share/hestia/prolog/hestia.pl");  // installed beside the binary, but the override is wrong
  const std::string e = error_of(root_ / "usr" / "bin" / "hestia", (root_ / "empty").string());
  EXPECT_NE(e.find("HESTIA_DATA_DIR=" + (root_ / "empty").string() + " has no prolog/hestia.pl"), std::string::npos)
      << e;
  EXPECT_NE(e.find("or unset it"), std::string::npos) << e;
}

TEST_F(ResourcesTest, InstalledLayoutBesideTheExecutable) {
  put("usr/share/hestia/prolog/hestia.pl");
  put("usr/bin/hestia-resources.txt", marker("rules=/s/kb/prolog"));  // the installed layout comes first
  const auto r = find_resources(root_ / "usr" / "bin" / "hestia", "");
  EXPECT_EQ(r.rules, root_ / "usr" / "share" / "hestia" / "prolog");
  EXPECT_EQ(r.rules_state, root_ / "usr" / "share" / "hestia" / "hestia-rules.prc");
  EXPECT_EQ(r.facts, root_ / "usr" / "share" / "hestia" / "facts");
  EXPECT_NE(r.origin.find("installed beside"), std::string::npos) << r.origin;
}

TEST_F(ResourcesTest, BuildTreeMarkerInAFolderAboveTheExecutable) {
  const fs::path m = put("build/hestia-resources.txt", marker("rules=/s/kb/prolog"));
  const auto r = find_resources(root_ / "build" / "tests" / "kb" / "kb_tests", "");
  EXPECT_EQ(r.rules, "/s/kb/prolog");
  EXPECT_EQ(r.rules_state, "/b/kb/hestia-rules.prc");
  EXPECT_EQ(r.facts, "/s/facts");
  EXPECT_EQ(r.examples, "/s/examples");
  EXPECT_TRUE(r.people_cohort.empty());  // optional: markers from before the cohort have no line
  EXPECT_TRUE(r.people_model.empty());
  EXPECT_NE(r.origin.find(m.string()), std::string::npos) << r.origin;
  put("build/hestia-resources.txt", marker("rules=/s/kb/prolog") +
                                        "people_cohort=/s/data/people/cohort\npeople_model=/b/share/hestia/people/model\n");
  const auto with = find_resources(root_ / "build" / "hestia", "");
  EXPECT_EQ(with.people_cohort, "/s/data/people/cohort");
  EXPECT_EQ(with.people_model, "/b/share/hestia/people/model");
}

TEST_F(ResourcesTest, BrokenMarkerNamesItsLineAndTheFix) {
  const fs::path m = put("build/hestia-resources.txt", marker("rules=kb/prolog"));
  std::string e = error_of(root_ / "build" / "hestia");
  EXPECT_NE(e.find(m.string() + ":2: expected key=/absolute/path, found 'rules=kb/prolog'"), std::string::npos) << e;
  EXPECT_NE(e.find("re-run cmake"), std::string::npos) << e;
  put("build/hestia-resources.txt", "rules=/s/kb/prolog\n");
  e = error_of(root_ / "build" / "hestia");
  EXPECT_NE(e.find(m.string() + ": no 'rules_state=' line"), std::string::npos) << e;
}

TEST_F(ResourcesTest, NothingFoundSaysWhereItLookedAndWhatToDo) {
  const std::string e = error_of(root_ / "opt" / "bin" / "hestia");
  EXPECT_NE(e.find("not found for " + (root_ / "opt" / "bin" / "hestia").string()), std::string::npos) << e;
  EXPECT_NE(e.find((root_ / "opt" / "share" / "hestia").string() + "/prolog/hestia.pl"), std::string::npos) << e;
  EXPECT_NE(e.find("hestia-resources.txt in " + (root_ / "opt" / "bin").string() + " or above"), std::string::npos)
      << e;
  EXPECT_NE(e.find("cmake --install"), std::string::npos) << e;
  EXPECT_NE(e.find("set HESTIA_DATA_DIR"), std::string::npos) << e;
}

// This test binary lives in the build tree: it finds the source tree's
// rules and houses and the build's saved state through the marker CMake
// wrote, and the engine's defaults follow.
TEST_F(ResourcesTest, ThisBuildTreeUsesTheSourceTreeThroughItsMarker) {
  if (std::getenv("HESTIA_DATA_DIR")) GTEST_SKIP() << "HESTIA_DATA_DIR is set";
  const auto& r = resources();
  EXPECT_EQ(fs::weakly_canonical(r.rules), fs::weakly_canonical(fs::path(HESTIA_SOURCE_DIR) / "kb" / "prolog"));
  EXPECT_EQ(fs::weakly_canonical(r.facts), fs::weakly_canonical(fs::path(HESTIA_SOURCE_DIR) / "facts"));
  EXPECT_TRUE(fs::exists(r.examples / "scripts" / "thesis_morning.pl"));
  EXPECT_TRUE(fs::exists(r.people_cohort / "s11" / "1.pgm"));
  EXPECT_EQ(r.rules_state.filename(), "hestia-rules.prc");
  EXPECT_NE(r.origin.find("hestia-resources.txt"), std::string::npos) << r.origin;
  if (!std::getenv("HESTIA_FACTS_DIR")) {
    EXPECT_EQ(Engine::default_house(), r.facts / "thesis_house.pl");
  }
}

}  // namespace
}  // namespace hestia::kb
