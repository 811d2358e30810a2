// SPDX-License-Identifier: Apache-2.0
// A sweep's progress on stderr. On a terminal, a bar redrawn in place at
// every update (the executor sends one at least every quarter second from the
// start, with the runs in flight), fitted to the terminal's width. Elsewhere
// (a file, a CI log, which a bar's carriage returns would garble), a plain
// line at every tenth of the runs and at least every 30 s: a heartbeat.
// Runs that missed a threshold are "missed", runs with no result "errors".
#pragma once

#include <cstdio>
#include <string>

#include "sim/sweep/sweep_executor.h"

namespace driftlab {

class ProgressBar {
 public:
  // A terminal is drawn on as wide as it is (TIOCGWINSZ, else $COLUMNS, else 80).
  explicit ProgressBar(std::FILE* stream);
  // For tests: `columns` wide when `terminal`.
  ProgressBar(std::FILE* stream, bool terminal, int columns);
  void update(const SweepProgress& progress);
  // Ends the bar's line.
  void finish();

  static constexpr double kHeartbeatS = 30.0;

 private:
  std::FILE* stream_;
  bool terminal_;
  int columns_;
  bool drawn_ = false;
  bool started_ = false;
  std::size_t last_tenth_ = 0;
  double last_line_s_ = 0.0;
};

// "12/40 runs (2 running, 37%), 1 missed, 0 errors, 0:14 elapsed, ETA 0:31":
// what both forms say.
std::string progress_text(const SweepProgress& progress);

}  // namespace driftlab
