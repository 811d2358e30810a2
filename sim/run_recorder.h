// Records a run (or a replay) one record at a time: the truth and every
// estimator's estimate at each record instant, and every sonar reading. Each
// record is scored (TrajectoryMetricsAccumulator) and hashed as it comes, and
// written to the run folder's files when streaming to one, so a run of any
// length needs memory only for what it keeps: everything by default, or the
// last `keep_last` records and readings (enough for a snapshot's trails).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "estimators/pose_estimator.h"
#include "estimators/trajectory_metrics.h"
#include "sim/run_result.h"

namespace driftlab {

class RunFolderWriter;

// What a streaming run keeps: at 10 records a second, the last 5 minutes,
// which every snapshot of a shorter run shows whole.
constexpr std::size_t kTrailRecords = 3000;

struct RecordOptions {
  std::size_t keep_last = std::numeric_limits<std::size_t>::max();
  RunFolderWriter* folder = nullptr;  // when set, every record and reading is written there as it comes
};

class RunRecorder {
 public:
  // `result` comes from start_run_result for the same estimators; both must
  // outlive the recorder. Without truth, nothing is scored (all metrics NaN).
  RunRecorder(RunResult* result, const std::vector<std::unique_ptr<PoseEstimator>>& estimators, bool has_truth,
              const RecordOptions& options = {});

  // The record at t_s: `truth` (required when has_truth) and each estimator's
  // current estimate and covariance.
  void record(double t_s, const Pose2* truth);
  void add_sonar(const SonarRecord& reading);
  // Each estimate's metrics and the trajectory hash, into the result.
  void finish();

 private:
  void keep_last_records();

  RunResult* result_;
  const std::vector<std::unique_ptr<PoseEstimator>>& estimators_;
  bool has_truth_;
  RecordOptions options_;
  std::vector<TrajectoryMetricsAccumulator> metrics_;
  // One hash a stream: truth, then each estimate's poses and covariances, then the sonar.
  std::uint64_t truth_hash_;
  std::vector<std::uint64_t> pose_hashes_, covariance_hashes_;
  std::uint64_t sonar_hash_;
  std::vector<bool> has_covariance_;
  std::size_t records_ = 0;
};

}  // namespace driftlab
