// SPDX-License-Identifier: Apache-2.0
// A long read's progress line: nothing for a read under two seconds; past
// them, a line at every tenth in a log (one redrawn line on a terminal), and
// the time it took at its end.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tools/read_progress_line.h"

namespace driftlab {
namespace {

std::string printed(bool terminal, const std::vector<std::pair<ReadProgress, double>>& reports) {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* stream = ::open_memstream(&text, &size);
  {
    ReadProgressLine line(stream, terminal);
    for (const auto& [progress, now_s] : reports) line.report(progress, now_s);
  }
  std::fclose(stream);
  std::string out(text, size);
  std::free(text);
  return out;
}

TEST(ReadProgressLine, SaysNothingOfAShortReadAndATenthAtATimeOfALongOne) {
  EXPECT_EQ(printed(false, {{{"a.bag, topic /tf", 0.0, false}, 100.0}, {{"a.bag, topic /tf", 0.9, false}, 101.9},
                            {{"a.bag, topic /tf", 1.0, true}, 101.95}}),
            "");
  EXPECT_EQ(printed(false, {{{"b.bag, topic /odom", 0.0, false}, 10.0},
                            {{"b.bag, topic /odom", 0.1, false}, 11.0},
                            {{"b.bag, topic /odom", 0.31, false}, 12.5},
                            {{"b.bag, topic /odom", 0.35, false}, 12.9},
                            {{"b.bag, topic /odom", 0.42, false}, 13.4},
                            {{"b.bag, topic /odom", 1.0, true}, 16.0},
                            {{"c.txt", 0.0, false}, 16.0},
                            {{"c.txt", 1.0, true}, 17.0}}),
            "reading b.bag, topic /odom: 31%, 2 s\n"
            "reading b.bag, topic /odom: 42%, 3 s\n"
            "reading b.bag, topic /odom: done in 6.0 s\n");
  EXPECT_EQ(printed(true, {{{"b.bag, topic /odom", 0.0, false}, 0.0},
                           {{"b.bag, topic /odom", 0.5, false}, 2.5},
                           {{"b.bag, topic /odom", 0.51, false}, 2.6},
                           {{"b.bag, topic /odom", 1.0, true}, 4.0}}),
            "\r\033[Kreading b.bag, topic /odom: 50%, 2 s\r\033[Kreading b.bag, topic /odom: 51%, 3 s"
            "\r\033[Kreading b.bag, topic /odom: done in 4.0 s\n");
}

}  // namespace
}  // namespace driftlab
