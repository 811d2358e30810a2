// SPDX-License-Identifier: Apache-2.0
#include "tools/progress_bar.h"

#include <cmath>
#include <string>

#include <unistd.h>

namespace driftlab {

namespace {

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// From the pace of the runs made now (resumed ones took no time).
double eta_s(const SweepProgress& p) {
  const std::size_t made = p.done - p.resumed;
  if (made == 0) return NAN;
  return p.elapsed_s / static_cast<double>(made) * static_cast<double>(p.total - p.done);
}

}  // namespace

ProgressBar::ProgressBar(std::FILE* stream) : stream_(stream), terminal_(::isatty(::fileno(stream)) != 0) {}

void ProgressBar::update(const SweepProgress& p) {
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = p.total ? static_cast<int>(kWidth * p.done / p.total) : kWidth;
    std::fprintf(stream_, "\r[%s%s] %zu/%zu runs, %zu failed, ETA %s   ", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), p.done, p.total, p.failed, clock_text(eta_s(p)).c_str());
    std::fflush(stream_);
    drawn_ = true;
    return;
  }
  const std::size_t tenth = p.total ? 10 * p.done / p.total : 10;
  if (tenth == last_tenth_ && p.elapsed_s - last_line_s_ < 30.0 && p.done != p.total) return;
  last_tenth_ = tenth;
  last_line_s_ = p.elapsed_s;
  std::fprintf(stream_, "sweep: %zu/%zu runs done, %zu failed, %s elapsed, ETA %s\n", p.done, p.total, p.failed,
               clock_text(p.elapsed_s).c_str(), clock_text(eta_s(p)).c_str());
  std::fflush(stream_);
}

void ProgressBar::finish() {
  if (terminal_ && drawn_) std::fprintf(stream_, "\n");
  drawn_ = false;
}

}  // namespace driftlab
