// SPDX-License-Identifier: Apache-2.0
// A long read's progress on stderr (read_progress.h's reports), once a read
// has taken over two seconds: on a terminal one line redrawn in place, and
// elsewhere (a file, a CI log) a plain line at every tenth of the read.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "sim/logs/read_progress.h"

namespace driftlab {

class ReadProgressLine {
 public:
  explicit ReadProgressLine(std::FILE* stream);
  // For tests: a terminal or not (report() takes the clock's reading, in seconds).
  ReadProgressLine(std::FILE* stream, bool terminal);
  void report(const ReadProgress& progress, double now_s);
  // What listens: report() at the steady clock's time.
  ReadProgressListener listener();

  static constexpr double kQuietS = 2.0;  // a read shorter than this says nothing

 private:
  std::FILE* stream_;
  bool terminal_;
  std::string what_;   // the read under way
  double started_s_ = 0.0;
  int last_tenth_ = -1;
  bool shown_ = false;  // of this read
};

}  // namespace driftlab
