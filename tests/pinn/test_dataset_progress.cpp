// The progress indicator of datagen (common/progress.hpp): durations, the line, the ETA and
// the off-terminal output. (Kept with the dataset tests: datagen is its first user.)
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>

#include "common/error.hpp"
#include "common/progress.hpp"

using namespace pinnpc;

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(0.0), "0s");
  EXPECT_EQ(format_duration(42.4), "42s");
  EXPECT_EQ(format_duration(59.6), "1m00s");
  EXPECT_EQ(format_duration(187.0), "3m07s");
  EXPECT_EQ(format_duration(3720.0), "1h02m");
  EXPECT_EQ(format_duration(-1.0), "--");
  EXPECT_EQ(format_duration(1.0 / 0.0), "--");
}

TEST(Progress, LineHasBarFractionCountAndEta) {
  ProgressSettings s;
  s.label = "datagen";
  s.unit = "instances";
  s.bar_width = 10;
  // 25 of 100 after 30 s: rate 1/1.2 s, 75 left → ETA 90 s.
  EXPECT_EQ(format_progress(s, 25.0, 100.0, 30.0, true),
            "datagen [##--------]  25.0% 25/100 instances  elapsed 30s  ETA 1m30s");
  EXPECT_EQ(format_progress(s, 25.0, 100.0, 30.0, false), "datagen  25.0% 25/100 instances  elapsed 30s  ETA 1m30s");
  // Fractional progress counts in the ETA and the bar, the count shows finished units.
  EXPECT_EQ(format_progress(s, 2.5, 4.0, 10.0, true), "datagen [######----]  62.5% 2/4 instances  elapsed 10s  ETA 6s");
  EXPECT_EQ(format_progress(s, 0.0, 4.0, 3.0, true), "datagen [----------]   0.0% 0/4 instances  elapsed 3s  ETA --");
  EXPECT_EQ(format_progress(s, 4.0, 4.0, 8.0, true), "datagen [##########] 100.0% 4/4 instances  elapsed 8s  ETA 0s");
}

TEST(Progress, OffTerminalPrintsPlainLinesAtTheIntervalAndAtTheEnd) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressSettings s;
  s.label = "job";
  s.unit = "items";
  s.plain_interval_s = 0.5;
  {
    Progress p(s, 10.0, f, false);
    EXPECT_FALSE(p.terminal());
    p.update(1.0);  // before the first interval: nothing
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    p.update(5.0);  // prints
    p.update(6.0);  // within the interval: nothing
    p.finish();
    p.finish();  // only once
  }
  std::rewind(f);
  char buf[4096] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string out(buf, n);
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_EQ(out.find('['), std::string::npos);  // no bar off a terminal
  ASSERT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
  EXPECT_EQ(out.rfind("job  50.0% 5/10 items  elapsed ", 0), 0u) << out;
  EXPECT_NE(out.find("job 100.0% 10/10 items"), std::string::npos) << out;
}

TEST(Progress, TerminalRedrawsInPlace) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  ProgressSettings s;
  s.label = "job";
  s.redraw_interval_s = 0.0;
  s.bar_width = 4;
  {
    Progress p(s, 2.0, f, true);
    p.update(1.0);
    p.finish();
  }
  std::rewind(f);
  char buf[4096] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string out(buf, n);
  EXPECT_EQ(out.rfind("\rjob [##--]  50.0% 1/2 items", 0), 0u) << out;
  EXPECT_NE(out.find("\rjob [####] 100.0% 2/2 items"), std::string::npos);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);
  EXPECT_EQ(out.back(), '\n');
}

TEST(Progress, ValidatesSettings) {
  ProgressSettings s;
  s.bar_width = 0;
  EXPECT_THROW(Progress(s, 1.0, stderr, false), InputError);
  s = ProgressSettings{};
  s.plain_interval_s = -1.0;
  EXPECT_THROW(s.validate(), InputError);
}
