// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/read_progress.h"

#include <algorithm>
#include <utility>

namespace driftlab {

namespace {

thread_local ReadProgressListener listener_now;

}  // namespace

ReadProgressListening::ReadProgressListening(ReadProgressListener listener) : previous_(std::move(listener_now)) {
  listener_now = std::move(listener);
}

ReadProgressListening::~ReadProgressListening() { listener_now = std::move(previous_); }

ReadProgressReporter::ReadProgressReporter(std::string what, std::uint64_t total_work)
    : what_(std::move(what)), total_(std::max<std::uint64_t>(total_work, 1)), listening_(static_cast<bool>(listener_now)) {}

ReadProgressReporter::~ReadProgressReporter() {
  if (listening_ && listener_now) listener_now({what_, 1.0, true});
}

void ReadProgressReporter::at(std::uint64_t work_done) {
  if (!listening_ || work_done < next_) return;
  const std::uint64_t step = std::max<std::uint64_t>(total_ / 100, 1);
  next_ = (work_done / step + 1) * step;
  if (listener_now) listener_now({what_, std::min(1.0, static_cast<double>(work_done) / static_cast<double>(total_)), false});
}

}  // namespace driftlab
