// SPDX-License-Identifier: Apache-2.0
// A run folder: truth.tum and <estimator>.tum (TUM: t x y z qx qy qz qw),
// <estimator>.cov, trajectory.csv (truth and every estimate per sample),
// sonar.csv, map.csv, snapshots, metrics.json, a copy of the scenario, and
// <estimator>.log for an estimator with diagnostics (a program's stderr). The
// folder is written under a temporary name and renamed into place only when
// complete, so a half-written folder never passes for a result. An existing
// run folder at the same path is replaced only when driftlab wrote all of it
// (owned_folder.h); any other existing path is refused.
#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimators/sampled_pose.h"
#include "sim/session/expectations.h"
#include "sim/session/owned_folder.h"
#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// One estimate at one record, as the trajectory files show it.
struct RecordedEstimate {
  Pose2 pose;
  std::optional<Eigen::Matrix3d> covariance;
  double nees = 0.0;  // NaN when unknown
  std::size_t samples = 0;                // the sample set's size, for estimators that keep one
  std::optional<ClusterSummary> clusters;  // for a heaviest-cluster estimate
};

// trajectory.csv's columns beside an estimator's pose and covariance.
struct SampleColumns {
  bool count = false;     // NAME_samples
  bool clusters = false;  // NAME_clusters, NAME_cluster_weight
};

// Writes one run folder: the trajectory files row by row as the run goes
// (truth.tum, <estimator>.tum, <estimator>.cov, trajectory.csv, sonar.csv),
// then the rest at finish(), all in DIR.partial-PID, renamed to DIR when
// complete. A writer destroyed before finish() (the run threw, or was stopped)
// removes what it wrote.
class RunFolderWriter {
 public:
  // Refuses (std::runtime_error) a path that exists and is not a run folder
  // holding only what driftlab wrote.
  explicit RunFolderWriter(const std::string& directory);
  RunFolderWriter(const RunFolderWriter&) = delete;
  RunFolderWriter& operator=(const RunFolderWriter&) = delete;
  ~RunFolderWriter();

  const std::string& directory() const { return target_; }

  // Once, before the first sample: the estimators' names and which of them
  // have a covariance (their .cov files and covariance columns).
  void begin_trajectories(const std::vector<std::string>& estimator_names, const std::vector<bool>& has_covariance,
                          const std::vector<SampleColumns>& sample_columns = {});
  // One record; `truth` is null for a replay without ground truth.
  void write_sample(double t_s, const Pose2* truth, const std::vector<RecordedEstimate>& estimates);
  void write_sonar(const SonarRecord& record);
  void write_laser_scan(const LaserScanRecord& record);

  // map.csv, the snapshots, scenario.yaml, `extra_files` (paths inside the
  // folder, e.g. a recorded log), metrics.json; then the rename.
  void finish(const EstimationSetup& setup, const RunResult& result, const std::vector<ExpectationOutcome>& outcomes,
              const std::vector<std::pair<std::string, std::string>>& extra_files = {});

 private:
  std::ofstream open(const std::string& name);

  std::unique_ptr<FolderLock> lock_;  // one writer of the folder at a time
  std::string target_;
  std::string staging_;
  bool finished_ = false;
  std::vector<std::string> names_;
  std::vector<bool> has_covariance_;
  std::vector<SampleColumns> sample_columns_;
  std::ofstream truth_tum_, csv_, sonar_csv_, laser_csv_;
  std::vector<std::ofstream> estimate_tum_, estimate_cov_;
};

// What is left of a run an estimator failed: `<directory>.failed`, a folder
// of its own kind (never read as a result), holding error.json (`status:
// error`, the message, the estimator), the estimator's whole log as
// <estimator>.log (a program's stderr: its traceback, where the error line
// quotes only its end) and the scenario as read. It replaces only a failed
// run's folder driftlab wrote. Returns its path.
std::string write_failed_run_folder(const std::string& directory, const EstimationSetup& setup, const std::string& error,
                                    const std::string& estimator, const std::string& log);

// The whole folder of a finished run kept in memory: a RunFolderWriter fed
// from the result. Throws std::runtime_error (naming the path) when the folder
// cannot be written.
void write_run_folder(const std::string& directory, const EstimationSetup& setup, const RunResult& result,
                      const std::vector<ExpectationOutcome>& outcomes,
                      const std::vector<std::pair<std::string, std::string>>& extra_files = {});

// The metrics.json text (also used by tests and the bench).
std::string metrics_json(const EstimationSetup& setup, const RunResult& result,
                         const std::vector<ExpectationOutcome>& outcomes);

}  // namespace driftlab
