#include "clients/cli/progress_bar.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace asbuilt::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ProgressBar, Bytes) {
  EXPECT_EQ(FormatBytes(0), "0 B");
  EXPECT_EQ(FormatBytes(999), "999 B");
  EXPECT_EQ(FormatBytes(1000), "1.00 kB");
  EXPECT_EQ(FormatBytes(12'345), "12.3 kB");
  EXPECT_EQ(FormatBytes(4'560'000), "4.56 MB");
  EXPECT_EQ(FormatBytes(456'000'000), "456 MB");
  EXPECT_EQ(FormatBytes(999'999'999), "1.00 GB");  // never "1000.0 MB"
  EXPECT_EQ(FormatBytes(1'230'000'000), "1.23 GB");
  EXPECT_EQ(FormatBytes(std::numeric_limits<uint64_t>::max()), "18447 PB");
}

TEST(ProgressBar, Durations) {
  EXPECT_EQ(FormatDuration(0), "0:00");
  EXPECT_EQ(FormatDuration(5.4), "0:05");
  EXPECT_EQ(FormatDuration(65), "1:05");
  EXPECT_EQ(FormatDuration(3723), "1:02:03");
  EXPECT_EQ(FormatDuration(-1), "--:--");
  EXPECT_EQ(FormatDuration(std::nan("")), "--:--");
  EXPECT_EQ(FormatDuration(std::numeric_limits<double>::infinity()), "--:--");
}

TEST(ProgressBar, BarIsClampedAndHasTheWidthAsked) {
  EXPECT_EQ(FormatBar(0.0, 4), "[----]");
  EXPECT_EQ(FormatBar(0.5, 4), "[##--]");
  EXPECT_EQ(FormatBar(0.99, 4), "[###-]");
  EXPECT_EQ(FormatBar(1.0, 4), "[####]");
  EXPECT_EQ(FormatBar(7.0, 4), "[####]");
  EXPECT_EQ(FormatBar(-1.0, 4), "[----]");
  EXPECT_EQ(FormatBar(std::nan(""), 4), "[----]");
}

TEST(ProgressBar, TransferLineHasPercentBytesRateAndEta) {
  // 20 MB of 100 MB in 4 s: 5 MB/s, 80 MB left -> 16 s.
  const std::string line = FormatTransferLine("upload", 20'000'000, 100'000'000, 0, 4.0);
  EXPECT_THAT(line, HasSubstr("upload ["));
  EXPECT_THAT(line, HasSubstr(" 20%"));
  EXPECT_THAT(line, HasSubstr("20.0 MB / 100 MB"));
  EXPECT_THAT(line, HasSubstr("5.00 MB/s"));
  EXPECT_THAT(line, HasSubstr("ETA 0:16"));
}

TEST(ProgressBar, ResumedBytesCountTowardPercentButNotTowardRate) {
  // Resumed at 60 MB; 10 MB more in 2 s: 5 MB/s, 30 MB left -> 6 s.
  const std::string line = FormatTransferLine("upload", 70'000'000, 100'000'000, 60'000'000, 2.0);
  EXPECT_THAT(line, HasSubstr(" 70%"));
  EXPECT_THAT(line, HasSubstr("5.00 MB/s"));
  EXPECT_THAT(line, HasSubstr("ETA 0:06"));
}

TEST(ProgressBar, NoRateBeforeAnyTimeOrBytesAndEmptyTotalsAreDone) {
  EXPECT_THAT(FormatTransferLine("hash", 0, 100, 0, 0.0), AllOf(HasSubstr("ETA --:--"), Not(HasSubstr("MB/s"))));
  EXPECT_THAT(FormatTransferLine("hash", 50, 100, 50, 10.0), Not(HasSubstr("MB/s")));  // nothing moved this run
  EXPECT_THAT(FormatTransferLine("download", 0, 0, 0, 1.0), AllOf(HasSubstr("100%"), Not(HasSubstr("ETA"))));
  // Complete: the rate stays, the ETA goes.
  EXPECT_EQ(FormatTransferLine("upload", 10'000'000, 10'000'000, 0, 2.0),
            "upload [########################] 100%  10.0 MB / 10.0 MB  5.00 MB/s");
  // More bytes than announced (a server bug) clamps, never overflows.
  EXPECT_THAT(FormatTransferLine("download", 300, 100, 0, 1.0), AllOf(HasSubstr("100%"), Not(HasSubstr("ETA"))));
}

TEST(ProgressBar, JobLine) {
  EXPECT_EQ(FormatJobLine("running", "normals", 0.456, 72), "[##########--------------]  45%  running: normals  1:12");
  EXPECT_EQ(FormatJobLine("queued", "", 0.0, 0), "[------------------------]   0%  queued  0:00");
  EXPECT_THAT(FormatJobLine("running", "x", 2.0, 1), HasSubstr("100%"));
}

TEST(ProgressBar, DisabledLinesWriteNothingAndForcedOnesRedrawInPlace) {
  char buffer[512] = {};
  std::FILE* out = fmemopen(buffer, sizeof buffer, "w");
  ASSERT_NE(out, nullptr);
  {
    ProgressLine off(false, out);
    off.Show("hidden", true);
    off.Finish("hidden");
  }
  {
    ProgressLine on(true, out);
    on.Show("one", true);
    on.Show("two", false);  // within 100 ms of the first: throttled
    on.Show("three", true);
    on.Finish("done");
  }
  std::fclose(out);
  const std::string text(buffer);
  EXPECT_THAT(text, Not(HasSubstr("hidden")));
  EXPECT_THAT(text, Not(HasSubstr("two")));
  EXPECT_EQ(text, "\rone\x1b[K\rthree\x1b[K\rdone\x1b[K\n");
}

TEST(ProgressBar, ModeNeverAndAlwaysIgnoreTheTerminal) {
  EXPECT_FALSE(ProgressEnabled(ProgressMode::kNever));
  EXPECT_TRUE(ProgressEnabled(ProgressMode::kAlways));
}

}  // namespace
}  // namespace asbuilt::cli
