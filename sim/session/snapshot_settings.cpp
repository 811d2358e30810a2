// SPDX-License-Identifier: Apache-2.0
#include "sim/session/snapshot_settings.h"

#include <algorithm>

namespace driftlab {

std::vector<SnapshotTime> snapshot_times(const std::vector<SnapshotRequest>& requests, double duration_s) {
  std::vector<SnapshotTime> times;
  for (const SnapshotRequest& request : requests) {
    switch (request.kind) {
      case SnapshotRequest::Kind::kAt: times.push_back({std::min(request.time_s, duration_s), false}); break;
      case SnapshotRequest::Kind::kEnd: times.push_back({duration_s, true}); break;
      case SnapshotRequest::Kind::kEvery:
        for (double t = request.time_s; t <= duration_s + 1e-9; t += request.time_s) times.push_back({t, false});
        break;
    }
  }
  std::stable_sort(times.begin(), times.end(), [](const SnapshotTime& a, const SnapshotTime& b) { return a.t_s < b.t_s; });
  return times;
}

}  // namespace driftlab
