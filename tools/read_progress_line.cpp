// SPDX-License-Identifier: Apache-2.0
#include "tools/read_progress_line.h"

#include <unistd.h>

#include <cmath>

namespace driftlab {

ReadProgressLine::ReadProgressLine(std::FILE* stream) : ReadProgressLine(stream, ::isatty(::fileno(stream)) != 0) {}

ReadProgressLine::ReadProgressLine(std::FILE* stream, bool terminal) : stream_(stream), terminal_(terminal) {}

void ReadProgressLine::report(const ReadProgress& p, double now_s) {
  if (p.what != what_) {  // a new read
    what_ = p.what;
    started_s_ = now_s;
    last_tenth_ = -1;
    shown_ = false;
  }
  const double elapsed_s = now_s - started_s_;
  if (p.done) {
    if (shown_) std::fprintf(stream_, "%sreading %s: done in %.1f s\n", terminal_ ? "\r\033[K" : "", what_.c_str(), elapsed_s);
    std::fflush(stream_);
    what_.clear();
    return;
  }
  if (elapsed_s < kQuietS) return;
  const int percent = static_cast<int>(std::floor(100.0 * p.fraction));
  if (terminal_) {
    std::fprintf(stream_, "\r\033[Kreading %s: %d%%, %.0f s", what_.c_str(), percent, elapsed_s);
  } else {
    if (percent / 10 == last_tenth_) return;
    last_tenth_ = percent / 10;
    std::fprintf(stream_, "reading %s: %d%%, %.0f s\n", what_.c_str(), percent, elapsed_s);
  }
  std::fflush(stream_);
  shown_ = true;
}

ReadProgressListener ReadProgressLine::listener() {
  return [this](const ReadProgress& p) {
    report(p, std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count());
  };
}

}  // namespace driftlab
