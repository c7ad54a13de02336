// The house's time zone (hestia/kb/time_zone.hpp, kb/prolog/zone.pl): the
// C++ arithmetic across Europe/Berlin's 2026 changes (29 March, 25
// October), and what a daily 09:00 task and a task script's times are in
// UTC on those days when the house says timezone('Europe/Berlin').
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "hestia/kb/api.hpp"
#include "hestia/kb/knowledge_base.hpp"
#include "hestia/kb/time_zone.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hestia::kb;

// Seconds since the epoch of a UTC date and time.
double utc(int y, int mo, int d, int h, int mi) {
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  return static_cast<double>(timegm(&tm));
}

TEST(TimeZone, OffsetsAndWallTimesAcrossBerlinsChanges) {
  const std::string b = "Europe/Berlin";
  EXPECT_EQ(utc_offset(b, utc(2026, 3, 29, 0, 59)), 3600);  // 01:59 CET
  EXPECT_EQ(utc_offset(b, utc(2026, 3, 29, 1, 0)), 7200);   // 03:00 CEST
  EXPECT_EQ(utc_offset(b, utc(2026, 10, 25, 0, 59)), 7200);
  EXPECT_EQ(utc_offset(b, utc(2026, 10, 25, 1, 0)), 3600);
  // 09:00 local, as wall seconds, on the days around each change.
  EXPECT_EQ(local_to_utc(b, utc(2026, 3, 28, 9, 0)), utc(2026, 3, 28, 8, 0));
  EXPECT_EQ(local_to_utc(b, utc(2026, 3, 29, 9, 0)), utc(2026, 3, 29, 7, 0));
  EXPECT_EQ(local_to_utc(b, utc(2026, 10, 24, 9, 0)), utc(2026, 10, 24, 7, 0));
  EXPECT_EQ(local_to_utc(b, utc(2026, 10, 25, 9, 0)), utc(2026, 10, 25, 8, 0));
  // The gap (02:30 does not exist) and the fold (02:30 twice).
  EXPECT_EQ(local_to_utc(b, utc(2026, 3, 29, 2, 30)), utc(2026, 3, 29, 1, 30));
  EXPECT_EQ(local_to_utc(b, utc(2026, 10, 25, 2, 30)), utc(2026, 10, 25, 0, 30));
  EXPECT_EQ(local_to_utc("UTC", 12345.5), 12345.5);
  EXPECT_TRUE(valid_time_zone(b));
  EXPECT_FALSE(valid_time_zone("Europe/Berln"));
  EXPECT_FALSE(valid_time_zone(""));
  EXPECT_THROW(utc_offset("Europe/Berln", 0), std::invalid_argument);
  EXPECT_TRUE(valid_time_zone(machine_time_zone())) << machine_time_zone();
}

class BerlinHouse : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hestia_tz_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "zone.pl") << "timezone('Europe/Berlin').\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// The thesis house's daily 09:00 medication, in Berlin: 08:00Z in winter,
// 07:00Z in summer, the change days included; a script's start/2 and at/2
// times are local too, so `hestia run` and the rules agree.
TEST_F(BerlinHouse, DailyTaskAndScriptTimesAreLocal) {
  KnowledgeBase::Options o;
  o.facts = {fs::path(HESTIA_SOURCE_DIR) / "facts" / "thesis_house.pl", dir_ / "zone.pl"};
  KnowledgeBase kb(o);
  Engine& e = kb.engine();
  EXPECT_EQ(api::house_zone(e), "Europe/Berlin");  // what the controller's timelines print in
  struct Day {
    int m, d;
    int utc_hour;
  };
  for (const Day day : {Day{3, 28, 8}, Day{3, 29, 7}, Day{10, 24, 7}, Day{10, 25, 8}}) {
    const auto w = api::task_window(e, "medication", utc(2026, day.m, day.d, 0, 30));
    ASSERT_TRUE(w);
    EXPECT_EQ(w->first, utc(2026, day.m, day.d, day.utc_hour, 0)) << "2026-" << day.m << "-" << day.d;
    EXPECT_EQ(w->second - w->first, 15 * 60.0);
  }
  const auto due = api::due_tasks(e, utc(2026, 3, 29, 7, 0));
  EXPECT_NE(std::find(due.begin(), due.end(), "medication"), due.end());
  const auto later = api::due_tasks(e, utc(2026, 3, 29, 9, 0));  // 11:00 local: the walk, not the medication
  EXPECT_EQ(std::find(later.begin(), later.end(), "medication"), later.end());
  EXPECT_NE(std::find(later.begin(), later.end(), "walk"), later.end());

  std::ofstream(dir_ / "morning.pl") << "start(date(2026, 3, 29), 8:50).\nrobot(kitchen).\nrun_for(20).\n"
                                        "tasks(house).\nat(9:03, task_done(medication)).\n";
  const api::ScriptRead read = api::read_script(e, (dir_ / "morning.pl").string());
  ASSERT_TRUE(read.diagnostics.empty()) << read.diagnostics.front().to_string();
  EXPECT_EQ(read.script.args().at(0).as_double(), utc(2026, 3, 29, 6, 50));
  const auto& events = read.script.args().at(6).as_list();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].args().at(0).as_double(), utc(2026, 3, 29, 7, 3));
}

}  // namespace
