// SPDX-License-Identifier: Apache-2.0
// The one estimation session of a run or a replay: it owns the estimators a
// setup asks for, takes readings (encoder ticks, odometry increments, sonar
// readings) in time order from whatever produces them, the simulator or a
// recorded log, and takes the records at the record instants: the truth, when
// there is one, and every estimate with its covariance, each scored
// (TrajectoryMetricsAccumulator), hashed and, when streaming to a run folder,
// written there as it comes. A run of any length needs memory only for what it
// keeps: everything by default, or the last `keep_last` records and readings
// (enough for a snapshot's trails).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "estimators/encoder_reading.h"
#include "estimators/pose_estimator.h"
#include "estimators/trajectory_metrics.h"
#include "estimators/wheel_odometry.h"
#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

class RunFolderWriter;
class EstimationSession;

// What a streaming run keeps: at 10 records a second, the last 5 minutes,
// which every snapshot of a shorter run shows whole.
constexpr std::size_t kTrailRecords = 3000;

// Draws a snapshot of a session at its latest record (sim/render/ has the
// off-screen one), so that the session needs no GL.
class SnapshotTaker {
 public:
  virtual ~SnapshotTaker() = default;
  virtual Snapshot take(const EstimationSession& session, double t_s) = 0;
};

struct RecordOptions {
  std::size_t keep_last = std::numeric_limits<std::size_t>::max();
  RunFolderWriter* folder = nullptr;  // when set, every record and reading is written there as it comes
  SnapshotTaker* snapshots = nullptr;  // draws take_snapshot()'s; none: snapshots are not taken
  // Called at every record, before it is taken; what it throws ends the run
  // (the Python module's check for Ctrl-C). Empty: nothing is called.
  std::function<void()> before_record;
};

class EstimationSession {
 public:
  // The setup's estimators from its start pose. `setup` must outlive the
  // session. Without truth, nothing is scored (all metrics NaN).
  EstimationSession(const EstimationSetup& setup, bool has_truth, const RecordOptions& options = {});
  // The same with estimators the caller made (one for each of the setup's
  // estimator configs, in order, or any when the setup names none): the seam
  // where an estimator driftlab does not build itself joins a session.
  EstimationSession(const EstimationSetup& setup, std::vector<std::unique_ptr<PoseEstimator>> estimators,
                    bool has_truth, const RecordOptions& options = {});
  EstimationSession(const EstimationSession&) = delete;
  EstimationSession& operator=(const EstimationSession&) = delete;

  // Readings, in time order, to every estimator.
  void on_encoder(const EncoderReading& reading);
  void on_odometry(double t_s, const OdometryIncrement& raw);
  // The reading goes to the estimators; the record of it (with its true
  // kind and transducer pose, where known) is kept, hashed and streamed.
  void on_sonar(const SonarRecord& record);
  // The same for a laser scan.
  void on_laser_scan(const LaserScanRecord& record);

  // The record at t_s: `truth` (required when has_truth) and each
  // estimator's current estimate and covariance.
  void record(double t_s, const Pose2* truth);
  // A snapshot of the latest record, by the options' SnapshotTaker (none: nothing).
  void take_snapshot(double t_s);
  // Something the world or the log did (a kidnapping, a gap), for the result.
  void add_event(double t_s, const std::string& source, const std::string& what);

  const EstimationSetup& setup() const { return setup_; }
  const std::vector<std::unique_ptr<PoseEstimator>>& estimators() const { return estimators_; }
  // The estimator of that name, or nullptr.
  const PoseEstimator* find_estimator(const std::string& name) const;
  // What the session has so far (goals and the simulation's own figures are the caller's to fill in).
  RunResult& result() { return result_; }
  const RunResult& result() const { return result_; }

  // Ends the session: the estimators' events join the others in time order,
  // and each estimate's metrics and the trajectory hash go into the result,
  // which is returned.
  RunResult finish();

 private:
  void keep_last_records();

  const EstimationSetup& setup_;
  std::vector<std::unique_ptr<PoseEstimator>> estimators_;
  RunResult result_;
  bool has_truth_;
  RecordOptions options_;
  std::vector<TrajectoryMetricsAccumulator> metrics_;
  // One hash a stream: truth, then each estimate's poses and covariances, then the sonar, then the laser.
  std::uint64_t truth_hash_;
  std::vector<std::uint64_t> pose_hashes_, covariance_hashes_;
  std::uint64_t sonar_hash_;
  std::uint64_t laser_hash_;  // joins the trajectory hash only when a scan came (older runs keep theirs)
  std::size_t laser_scans_ = 0;
  std::vector<bool> has_covariance_;
  std::size_t records_ = 0;
};

}  // namespace driftlab
