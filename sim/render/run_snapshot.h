// SPDX-License-Identifier: Apache-2.0
// Off-screen snapshots of an estimation session, a run's or a replay's, at
// its latest record: the world, the robot where the truth has it (where the
// first estimate has it when there is no truth), each estimate with its trail,
// covariance and samples, and the latest reading of each sonar whose true pose
// is known.
#pragma once

#include <memory>

#include "sim/render/snapshot_renderer.h"
#include "sim/session/estimation_session.h"

namespace driftlab {

// The GL context is made at the first snapshot, at the setup's snapshot size,
// so a session that takes none needs none.
class OffscreenSnapshots final : public SnapshotTaker {
 public:
  Snapshot take(const EstimationSession& session, double t_s) override;

 private:
  std::unique_ptr<SnapshotRenderer> renderer_;
};

}  // namespace driftlab
