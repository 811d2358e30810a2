// One off-screen snapshot of a run or a replay at its latest recorded state:
// the world, the robot where the truth has it (where the first estimate has it
// when there is no truth), each estimate with its trail, covariance and
// samples, and the latest reading of each sonar whose true pose is known.
#pragma once

#include <memory>
#include <vector>

#include "estimators/pose_estimator.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "sim/snapshot_renderer.h"

namespace driftlab {

Snapshot take_snapshot(SnapshotRenderer& renderer, const Scenario& scenario, const RunResult& result,
                       const std::vector<std::unique_ptr<PoseEstimator>>& estimators, double t_s);

}  // namespace driftlab
