// SPDX-License-Identifier: Apache-2.0
#include "sim/session/estimation_session.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/sampled_pose.h"
#include "sim/external/checked_estimator.h"
#include "sim/session/estimator_factory.h"
#include "sim/session/run_folder.h"

namespace driftlab {

namespace {

bool finite(const Pose2& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad); }

// Drops all but the last `keep` elements once there are twice as many, so
// trimming costs O(1) a record.
template <typename T>
void keep_last(std::vector<T>* values, std::size_t keep) {
  if (values->size() <= 2 * keep) return;
  values->erase(values->begin(), values->end() - static_cast<std::ptrdiff_t>(keep));
}

}  // namespace

EstimationSession::EstimationSession(const EstimationSetup& setup, bool has_truth, const RecordOptions& options)
    : EstimationSession(setup, make_estimators(setup), has_truth, options) {}

EstimationSession::EstimationSession(const EstimationSetup& setup, std::vector<std::unique_ptr<PoseEstimator>> estimators,
                                     bool has_truth, const RecordOptions& options)
    : setup_(setup),
      estimators_(std::move(estimators)),
      has_truth_(has_truth),
      options_(options),
      metrics_(estimators_.size()),
      truth_hash_(kFnvOffsetBasis),
      pose_hashes_(estimators_.size(), kFnvOffsetBasis),
      covariance_hashes_(estimators_.size(), kFnvOffsetBasis),
      sonar_hash_(kFnvOffsetBasis),
      laser_hash_(kFnvOffsetBasis),
      has_covariance_(estimators_.size(), false) {
  if (options.keep_last == 0) throw std::invalid_argument("EstimationSession: keep_last must be > 0");
  if (!setup.estimators.empty() && setup.estimators.size() != estimators_.size()) {
    throw std::invalid_argument("EstimationSession: one estimator for each of the setup's estimator configs");
  }
  result_.scenario_name = setup.name;
  result_.seed = setup.seed;
  result_.estimates.resize(estimators_.size());
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    result_.estimates[i].name = estimators_[i]->name();
    result_.estimates[i].localizes =
        !setup.estimators.empty() && setup.estimators[i].localizes;
  }
}

void EstimationSession::on_encoder(const EncoderReading& reading) {
  for (auto& estimator : estimators_) estimator->on_encoder(reading);
}

void EstimationSession::on_odometry(double t_s, const OdometryIncrement& raw) {
  for (auto& estimator : estimators_) estimator->on_odometry(t_s, raw);
}

void EstimationSession::on_sonar(const SonarRecord& record) {
  for (auto& estimator : estimators_) estimator->on_sonar(record.reading);
  // A reading enters the hash as (t, range, transducer, kind).
  sonar_hash_ = hash_timed_pose({record.reading.t_s,
                                 {record.reading.range_m, static_cast<double>(record.reading.transducer),
                                  static_cast<double>(static_cast<int>(record.kind))}},
                                sonar_hash_);
  result_.sonar.push_back(record);
  if (options_.folder) options_.folder->write_sonar(record);
  keep_last(&result_.sonar, options_.keep_last);
}

void EstimationSession::on_laser_scan(const LaserScanRecord& record) {
  for (auto& estimator : estimators_) estimator->on_laser_scan(record.scan);
  // A scan enters the hash as (t, beam, range, kind) a beam.
  for (std::size_t b = 0; b < record.scan.ranges_m.size(); ++b) {
    const double kind = b < record.kinds.size() ? static_cast<double>(static_cast<int>(record.kinds[b])) : -1.0;
    laser_hash_ = hash_timed_pose({record.scan.t_s, {static_cast<double>(b), record.scan.ranges_m[b], kind}}, laser_hash_);
  }
  ++laser_scans_;
  result_.laser.push_back(record);
  if (options_.folder) options_.folder->write_laser_scan(record);
  keep_last(&result_.laser, options_.keep_last);
}

void EstimationSession::record(double t_s, const Pose2* truth) {
  if (has_truth_ != (truth != nullptr)) throw std::invalid_argument("EstimationSession: a record's truth must match has_truth");
  if (options_.before_record) options_.before_record();
  if (records_ == 0) {
    std::vector<std::string> names;
    std::vector<SampleColumns> sample_columns(estimators_.size());
    for (std::size_t i = 0; i < estimators_.size(); ++i) {
      has_covariance_[i] = estimators_[i]->covariance_map().has_value();
      names.push_back(estimators_[i]->name());
      sample_columns[i].count = estimators_[i]->sample_set() != nullptr;
      // driftlab's own sampled estimators say which cluster their estimate is.
      const auto* sampled = dynamic_cast<const SampledPoseEstimator*>(estimators_[i].get());
      sample_columns[i].clusters = sampled && sampled->cluster_summary().has_value();
    }
    if (options_.folder) options_.folder->begin_trajectories(names, has_covariance_, sample_columns);
  }
  ++records_;
  if (truth && !finite(*truth)) {
    // The simulated robot left the reals (the physics diverged): no estimate can be scored against it.
    throw std::runtime_error("the truth is not finite at t = " + std::to_string(t_s) + " s (" +
                             std::to_string(truth->x_m) + ", " + std::to_string(truth->y_m) + ", " +
                             std::to_string(truth->theta_rad) + "): the run has no result");
  }
  if (truth) {
    result_.truth.push_back({t_s, *truth});
    truth_hash_ = hash_timed_pose({t_s, *truth}, truth_hash_);
  }
  std::vector<RecordedEstimate> recorded(estimators_.size());
  bool all_finite = true;
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    EstimateResult& estimate = result_.estimates[i];
    const TimedPose sample{t_s, estimators_[i]->pose_map_base()};
    const std::optional<Eigen::Matrix3d> covariance = estimators_[i]->covariance_map();
    if (covariance.has_value() != has_covariance_[i]) {
      throw EstimatorFailure("estimator '" + estimators_[i]->name() + "' gave a covariance at some records only");
    }
    all_finite = all_finite && finite(sample.pose) && (!covariance || covariance->allFinite());
    pose_hashes_[i] = hash_timed_pose(sample, pose_hashes_[i]);
    double nees = std::nan("");
    if (truth) nees = metrics_[i].add({t_s, *truth}, sample, covariance ? &*covariance : nullptr);
    estimate.trajectory.push_back(sample);
    if (covariance) {
      covariance_hashes_[i] = hash_covariance(*covariance, covariance_hashes_[i]);
      estimate.covariances.push_back(*covariance);
      estimate.nees.push_back(nees);
    }
    recorded[i] = {sample.pose, covariance, nees, 0, std::nullopt};
    if (const SampleSet* samples = estimators_[i]->sample_set()) {
      recorded[i].samples = samples->size();
      estimate.sample_counts.push_back(samples->size());
      if (const auto* sampled = dynamic_cast<const SampledPoseEstimator*>(estimators_[i].get())) {
        recorded[i].clusters = sampled->cluster_summary();
        if (recorded[i].clusters) estimate.clusters.push_back(*recorded[i].clusters);
      }
    }
  }
  if (!all_finite) ++result_.non_finite_records;
  if (options_.folder) options_.folder->write_sample(t_s, truth, recorded);
  keep_last_records();
}

void EstimationSession::take_snapshot(double t_s) {
  if (options_.snapshots) result_.snapshots.push_back(options_.snapshots->take(*this, t_s));
}

void EstimationSession::add_event(double t_s, const std::string& source, const std::string& what) {
  result_.events.push_back({t_s, source, what});
}

const PoseEstimator* EstimationSession::find_estimator(const std::string& name) const {
  for (const auto& estimator : estimators_) {
    if (estimator->name() == name) return estimator.get();
  }
  return nullptr;
}

void EstimationSession::keep_last_records() {
  const std::size_t keep = options_.keep_last;
  keep_last(&result_.truth, keep);
  for (EstimateResult& estimate : result_.estimates) {
    keep_last(&estimate.trajectory, keep);
    keep_last(&estimate.covariances, keep);
    keep_last(&estimate.nees, keep);
    keep_last(&estimate.sample_counts, keep);
    keep_last(&estimate.clusters, keep);
  }
}

RunResult EstimationSession::finish() {
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    const PoseEstimator& estimator = *estimators_[i];
    for (const EstimatorEvent& event : estimator.events()) result_.events.push_back({event.t_s, estimator.name(), event.what});
    result_.estimates[i].diagnostics = estimator.diagnostics();
  }
  std::stable_sort(result_.events.begin(), result_.events.end(),
                   [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
  std::vector<std::uint64_t> hashes = {truth_hash_};
  for (std::size_t i = 0; i < estimators_.size(); ++i) {
    EstimateResult& estimate = result_.estimates[i];
    estimate.metrics = has_truth_ && metrics_[i].samples() > 0 ? metrics_[i].metrics() : unscored_metrics();
    hashes.push_back(pose_hashes_[i]);
    hashes.push_back(covariance_hashes_[i]);
  }
  hashes.push_back(sonar_hash_);
  if (laser_scans_ > 0) hashes.push_back(laser_hash_);
  result_.trajectory_hash = combine_hashes(hashes);
  result_.records = records_;
  return std::move(result_);
}

}  // namespace driftlab
