// SPDX-License-Identifier: Apache-2.0
// What an estimation session needs, whether a simulation or a recorded log
// feeds it: the robot and its map, the estimators with their own model
// parameters, when to record, what to expect of the scores, and which
// snapshots to take. A scenario (sim/run/scenario.h) is this plus the
// simulation; a replay config (sim/logs/log_replay.h) is this plus the logs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimators/diff_drive_geometry.h"
#include "estimators/pose2.h"
#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"
#include "sim/estimator_types/estimator_type.h"
#include "sim/model/robot_description.h"
#include "sim/model/laser_settings.h"
#include "sim/model/sonar_settings.h"
#include "sim/model/world_description.h"
#include "sim/session/snapshot_settings.h"

namespace driftlab {

// `expect: {goals: {...}}` bounds the goto commands' goal errors over all goals.
inline constexpr const char* kGoalsExpectationKey = "goals";
const std::vector<std::string>& goal_metric_names();

// A bound on one metric of one estimator (or of the goals): min <= value <= max.
struct Expectation {
  std::string estimator;
  std::string metric;
  std::optional<double> min;
  std::optional<double> max;
  SourcePosition where;
};

// A bound on a statistic over a sweep's runs (`expect_sweep:`), judged by
// `driftlab sweep --check` for every grid combination. A rate or a mean is
// judged by its 95% interval: the bound is missed only when the whole interval
// lies beyond it, i.e. the sweep shows at 95% confidence that it is missed.
// Medians and percentiles are judged as measured.
struct SweepExpectation {
  enum class Kind {
    kSuccessRate,    // fraction of runs where the estimator's `expect:` bounds all held (Wilson)
    kConvergedRate,  // fraction of runs where a localization estimate converged (Wilson)
    kNeesConsistent, // the mean NEES lies inside its χ² band
    kMetric,         // `statistic` of a metric: mean (Student t), median, p5 or p95
  };
  std::string estimator;
  Kind kind = Kind::kSuccessRate;
  std::string metric;     // kMetric
  std::string statistic;  // kMetric
  std::optional<double> min;
  std::optional<double> max;
  // `prove: true`: passed only when the whole interval lies on the bound's
  // side (the sweep shows the bound holds), not merely when it reaches it.
  bool prove = false;
  SourcePosition where;

  std::string name() const;  // "mcl.success_rate", "dead_reckoning.ate_rmse_m.mean"
};

// A margin a candidate's sweep may not be shown to exceed against a
// baseline's (`expect_compare:`), judged by `driftlab compare BASE CANDIDATE
// --check`: per grid combination, the change of the metric's mean from the
// baseline to the candidate, tested one-sided (paired by seed when both swept
// the same seeds) for exceeding the margin, Holm-corrected across every margin
// and combination at 5%.
struct CompareMargin {
  std::string estimator;
  std::string metric;      // a per-run metric (TrajectoryMetrics::names()), or success_rate
  bool rise = true;        // the margin bounds a rise of the mean (else a drop)
  double amount = 0.0;     // absolute, in the metric's unit, or a fraction of the baseline's mean
  bool relative = false;   // amount a fraction ("10%")
  bool prove = false;      // pass only when shown within the margin, not merely not shown beyond it
  SourcePosition where;

  std::string name() const;  // "gaussian.ate_rmse_m rises at most 10%"
};

struct EstimationSetup {
  std::string name;
  std::string description;
  std::string source_file;
  std::string source_text;  // the config as it was read at load: the copy a run folder keeps
  // Each --set and --grid override's key and origin ("--set k=v"), in order:
  // an error found only when the run starts (a program refusing its params)
  // names the override that set the value, as one found at load does.
  std::vector<std::pair<std::string, std::string>> override_origins;
  WorldDescription world;  // a scenario's with its surface overrides applied; empty in a replay without one
  RobotDescription robot;
  std::uint64_t seed = 1;
  // A scenario's duration_s; a replay's log span from its first stamp.
  double duration_s = 60.0;
  Pose2 X_map_base_start;
  // start.sigma: how well the start is known (diagonal, x y θ); the Gaussian
  // starts with it and a sample set is drawn from it. Zero: known exactly.
  Eigen::Matrix3d start_covariance = Eigen::Matrix3d::Zero();
  // `odometry_calibration:` the robot's odometry as calibrated (UMBmark's
  // per-wheel scales and its wheelbase): what the controller and every
  // estimator take the wheels to be, over the URDF's nominal geometry.
  double odometry_left_wheel_scale = 1.0;
  double odometry_right_wheel_scale = 1.0;
  double odometry_wheel_separation_scale = 1.0;
  double record_period_s = 0.1;
  SonarSettings sonar;
  LaserSettings laser;
  std::vector<EstimatorConfig> estimators;
  std::vector<Expectation> expectations;
  std::vector<SweepExpectation> sweep_expectations;
  std::uint64_t sweep_seed_count = 0;  // expect_sweep.seeds: sweeps default to seeds 1..this (0: unset)
  std::vector<CompareMargin> compare_margins;
  std::vector<SnapshotRequest> snapshots;
  SnapshotOptions snapshot_options;

  // The URDF's nominal geometry with odometry_calibration applied.
  DiffDriveGeometry odometry_geometry() const;
};

// How read_estimation_setup reads a config.
struct SetupReading {
  bool replay = false;  // a replay's config: the world is optional
  std::optional<std::uint64_t> seed_override;
  // Keys of `sonar:` and `laser:` that the caller has read itself (a
  // replay's: where the readings come from); any other key there that the
  // sensor's model does not know is refused.
  std::vector<std::string> sonar_source_keys, laser_source_keys;
};

// Reads the keys a scenario and a replay config share, each block once, from
// the config's top-level map: name, description, robot, world, seed, start,
// odometry_calibration, record, sonar, laser, estimators, expect, expect_sweep, expect_compare. The
// caller reads its own keys from the same map, then the snapshots, and calls
// root.finish(). Throws ConfigError with file, line, column and field.
EstimationSetup read_estimation_setup(YamlMap& root, const SetupReading& reading);

// `expect_sweep:` into s->sweep_expectations, its estimators those of
// s->estimators (a success_rate needs `expect:` bounds on its estimator in
// s->expectations): a scenario's block, and the one `driftlab score` reads
// from its bounds file. Throws ConfigError at the key.
void read_sweep_expectations(YamlMap block, EstimationSetup* s);
// `expect_compare:` into s->compare_margins: per estimator, per metric, one
// of rise_at_most, drop_at_most or worse_by_at_most (a number in the
// metric's unit or a percentage of the baseline's mean) and `prove`.
void read_compare_margins(YamlMap block, EstimationSetup* s);

// `snapshots:` and `snapshot:`, whose times must fall inside `duration_s`
// (a replay's is not known until its log is read: it passes a bound).
void read_snapshot_requests(YamlMap& root, double duration_s, EstimationSetup* setup);

}  // namespace driftlab
