// SPDX-License-Identifier: Apache-2.0
// How far a long read of a log or a bag topic has come, for whoever shows it.
// Readers report as they go (ReadProgressReporter); a command that wants to
// show it listens for the length of a scope on its thread
// (ReadProgressListening). Nothing listens by default, so a library caller
// or a sweep's worker prints nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace driftlab {

struct ReadProgress {
  std::string what;       // "runs/fit.bag, topic /tf" or a text log's path
  double fraction = 0.0;  // of this read, 0 to 1
  bool done = false;      // the read's last report
};
using ReadProgressListener = std::function<void(const ReadProgress&)>;

// Reading on this thread reports to `listener` while this lives.
class ReadProgressListening {
 public:
  explicit ReadProgressListening(ReadProgressListener listener);
  ~ReadProgressListening();
  ReadProgressListening(const ReadProgressListening&) = delete;
  ReadProgressListening& operator=(const ReadProgressListening&) = delete;

 private:
  ReadProgressListener previous_;
};

// One read's reports: at every 1/100 of its work, and when it ends.
class ReadProgressReporter {
 public:
  ReadProgressReporter(std::string what, std::uint64_t total_work);
  ~ReadProgressReporter();  // the last report
  void at(std::uint64_t work_done);

 private:
  std::string what_;
  std::uint64_t total_ = 0, next_ = 0;
  bool listening_ = false;
};

}  // namespace driftlab
