// SPDX-License-Identifier: Apache-2.0
// The snapshots a run or replay asks for (`snapshots:`, `snapshot:`): when
// the session takes them, and how they are drawn. Plain data; the renderer
// (sim/render/) draws them.
#pragma once

#include <cmath>
#include <vector>

namespace driftlab {

// When to take a snapshot: at a time, at the end, or every so often.
struct SnapshotRequest {
  enum class Kind { kAt, kEnd, kEvery };
  Kind kind = Kind::kEnd;
  double time_s = 0.0;  // kAt: the time; kEvery: the interval
};

// The frames a request takes in a run of `duration_s` (kEvery: at 0, then
// every interval up to the end).
inline double frames_taken(const SnapshotRequest& request, double duration_s) {
  return request.kind == SnapshotRequest::Kind::kEvery ? std::floor(duration_s / request.time_s) + 1.0 : 1.0;
}

// One snapshot due: at `t_s` from the start, or at the very end (`end`,
// t_s the duration), whichever record a run or a replay then draws.
struct SnapshotTime {
  double t_s = 0.0;
  bool end = false;
};

// Every snapshot the requests ask of a run of `duration_s`, in time order
// (kAt past the end is taken at the end's time; kEvery from one interval
// on). Computed here once, for the simulator's runs and the replays alike.
std::vector<SnapshotTime> snapshot_times(const std::vector<SnapshotRequest>& requests, double duration_s);

enum class SnapshotView { kMap, kRobot };

struct SnapshotOptions {
  int width_px = 1024;
  int height_px = 1024;
  SnapshotView view = SnapshotView::kMap;
  double robot_view_span_m = 8.0;  // width of the robot view
};

}  // namespace driftlab
