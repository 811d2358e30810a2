// SPDX-License-Identifier: Apache-2.0
// The sweep's progress: a plain line from the start, at each tenth and at
// least every 30 s off a terminal; a bar that fits the terminal's width on
// one; "missed" and "errors" apart.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "tools/progress_bar.h"

namespace driftlab {
namespace {

std::vector<std::string> lines_of(std::FILE* file) {
  std::rewind(file);
  std::vector<std::string> lines;
  std::string line;
  for (int c; (c = std::fgetc(file)) != EOF;) {
    if (c == '\n' || c == '\r') {
      if (!line.empty()) lines.push_back(line);
      line.clear();
    } else {
      line += static_cast<char>(c);
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

SweepProgress at(double elapsed_s, std::size_t done, double in_flight_share = 0.0) {
  SweepProgress p;
  p.total = 100;
  p.done = done;
  p.elapsed_s = elapsed_s;
  p.in_flight = in_flight_share > 0.0 ? 2 : 0;
  p.in_flight_share = in_flight_share;
  return p;
}

TEST(ProgressBar, OffATerminalAHeartbeatLineAtLeastEvery30Seconds) {
  std::FILE* file = std::tmpfile();
  ProgressBar bar(file, false, 80);
  // Long runs: no run finishes for two minutes, reports every quarter second.
  for (double t = 0.0; t <= 120.0; t += 0.25) bar.update(at(t, 0, t / 200.0));
  bar.update(at(121.0, 10));  // a tenth of the runs
  bar.update(at(121.5, 11));
  const std::vector<std::string> lines = lines_of(file);
  // At 0 s (the start), 30, 60, 90 and 120 s, then the first tenth.
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "sweep: 0/100 runs (0 running, 0%), 0 missed, 0 errors, 0:00 elapsed, ETA ?");
  EXPECT_EQ(lines[1], "sweep: 0/100 runs (2 running, 0%), 0 missed, 0 errors, 0:30 elapsed, ETA 5:32:50");  // 0.15 runs done in 30 s
  EXPECT_EQ(lines[5].rfind("sweep: 10/100 runs", 0), 0u) << lines[5];
  std::fclose(file);
}

TEST(ProgressBar, MissedThresholdsAndErrorsAreCountedApart) {
  SweepProgress p = at(10.0, 40);
  p.missed = 3;
  p.errors = 1;
  p.resumed = 20;
  // 20 runs made in 10 s: 60 more take 30 s.
  EXPECT_EQ(progress_text(p), "40/100 runs (0 running, 40%), 3 missed, 1 error, 0:10 elapsed, ETA 0:30");
}

TEST(ProgressBar, OnATerminalTheBarFitsTheWidth) {
  for (const int columns : {40, 80, 200}) {
    std::FILE* file = std::tmpfile();
    ProgressBar bar(file, true, columns);
    bar.update(at(5.0, 50, 1.0));
    bar.update(at(6.0, 51));
    bar.finish();
    const std::vector<std::string> lines = lines_of(file);
    ASSERT_EQ(lines.size(), 2u);
    for (const std::string& line : lines) {
      EXPECT_EQ(static_cast<int>(line.size()), columns - 1) << line;
      EXPECT_EQ(line[0], '[');
    }
    EXPECT_NE(lines[0].find("#####"), std::string::npos);  // half done: half the bar
    std::fclose(file);
  }
}

}  // namespace
}  // namespace driftlab
