// SPDX-License-Identifier: Apache-2.0
// A sweep's progress on stderr: a bar redrawn in place on a terminal, plain
// lines (every tenth of the runs, or every 30 s) when stderr is a file or a
// CI log, which a bar's carriage returns would garble.
#pragma once

#include <cstdio>

#include "sim/sweep/sweep_executor.h"

namespace driftlab {

class ProgressBar {
 public:
  explicit ProgressBar(std::FILE* stream);
  void update(const SweepProgress& progress);
  // Ends the bar's line.
  void finish();

 private:
  std::FILE* stream_;
  bool terminal_;
  bool drawn_ = false;
  std::size_t last_tenth_ = 0;
  double last_line_s_ = 0.0;
};

}  // namespace driftlab
