// SPDX-License-Identifier: Apache-2.0
#include "tools/progress_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <sys/ioctl.h>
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

// The runs' work done so far, in runs: those made now (resumed ones took no
// time) and the simulated-time share of those in flight.
double work_done(const SweepProgress& p) { return static_cast<double>(p.done - p.resumed) + p.in_flight_share; }

// From the pace of the work done now.
double eta_s(const SweepProgress& p) {
  const double done = work_done(p);
  if (!(done > 0.0)) return NAN;
  const double left = static_cast<double>(p.total - p.done) - p.in_flight_share;
  return p.elapsed_s / done * std::max(0.0, left);
}

int terminal_columns(std::FILE* stream) {
  winsize size{};
  if (::ioctl(::fileno(stream), TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  if (const char* columns = std::getenv("COLUMNS")) {
    const int n = std::atoi(columns);
    if (n > 0 && n < 10000) return n;
  }
  return 80;
}

}  // namespace

std::string progress_text(const SweepProgress& p) {
  const double share = p.total ? (static_cast<double>(p.done) + p.in_flight_share) / static_cast<double>(p.total) : 1.0;
  char text[256];
  std::snprintf(text, sizeof text, "%zu/%zu runs (%zu running, %.0f%%), %zu missed, %zu error%s, %s elapsed, ETA %s",
                p.done, p.total, p.in_flight, 100.0 * share, p.missed, p.errors, p.errors == 1 ? "" : "s",
                clock_text(p.elapsed_s).c_str(), clock_text(eta_s(p)).c_str());
  return text;
}

ProgressBar::ProgressBar(std::FILE* stream)
    : ProgressBar(stream, ::isatty(::fileno(stream)) != 0, terminal_columns(stream)) {}

ProgressBar::ProgressBar(std::FILE* stream, bool terminal, int columns)
    : stream_(stream), terminal_(terminal), columns_(std::max(columns, 20)) {}

void ProgressBar::update(const SweepProgress& p) {
  const std::string text = progress_text(p);
  if (terminal_) {
    // The bar takes what the text leaves, 10 to 40 columns; on a narrow
    // terminal the text is cut, never wrapped (a wrapped line is not redrawn).
    const int room = columns_ - 1 - static_cast<int>(text.size()) - 3;
    const int width = std::clamp(room, 10, 40);
    const double share = p.total ? (static_cast<double>(p.done) + p.in_flight_share) / static_cast<double>(p.total) : 1.0;
    const int filled = std::clamp(static_cast<int>(width * share), 0, width);
    std::string line = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " + text;
    if (static_cast<int>(line.size()) > columns_ - 1) line.resize(static_cast<std::size_t>(columns_ - 1));
    line.resize(static_cast<std::size_t>(columns_ - 1), ' ');  // covers what a longer line left
    std::fprintf(stream_, "\r%s", line.c_str());
    std::fflush(stream_);
    drawn_ = true;
    return;
  }
  const std::size_t tenth = p.total ? 10 * p.done / p.total : 10;
  const bool heartbeat = p.elapsed_s - last_line_s_ >= kHeartbeatS;
  if (started_ && tenth == last_tenth_ && !heartbeat && p.done != p.total) return;
  if (started_ && p.done == p.total && tenth == last_tenth_ && !heartbeat) return;  // said already
  started_ = true;
  last_tenth_ = tenth;
  last_line_s_ = p.elapsed_s;
  std::fprintf(stream_, "sweep: %s\n", text.c_str());
  std::fflush(stream_);
}

void ProgressBar::finish() {
  if (terminal_ && drawn_) std::fprintf(stream_, "\n");
  drawn_ = false;
}

}  // namespace driftlab
