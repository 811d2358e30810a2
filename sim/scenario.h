// A scenario: everything one headless run needs, loaded from scenarios/*.yaml
// and validated (see the README for every key, its unit and default). Paths
// inside a scenario are relative to the scenario file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimators/dead_reckoning.h"
#include "estimators/odometry_error_model.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/sampled_pose.h"
#include "estimators/pose2.h"
#include "sim/command_script.h"
#include "sim/config_error.h"
#include "sim/drive_controller.h"
#include "sim/model_odometry_encoders.h"
#include "sim/physics_world.h"
#include "sim/robot_body.h"
#include "sim/robot_description.h"
#include "sim/scenario_overrides.h"
#include "sim/snapshot_renderer.h"
#include "sim/sonar_ring.h"
#include "sim/wheel_encoders.h"
#include "sim/world_description.h"

namespace driftlab {

struct EstimatorConfig {
  enum class Type { kDeadReckoning, kGaussian, kSamples, kMcl };
  std::string name;  // the key under `estimators:`, used in outputs and `expect:`
  Type type = Type::kDeadReckoning;
  OdometryIntegration integration = OdometryIntegration::kStraightThenTurn;  // dead_reckoning
  OdometryCorrection correction;    // every type
  OdometryErrorModel error_model;   // gaussian, samples: the estimator's own belief
  SampledPoseSettings samples;      // samples, mcl
  MclSettings mcl;                  // mcl
};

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
// A bound on a long run's memory (`expect_memory:`): resident memory is
// sampled every `every_s` of simulated time, and from the first sample at or
// after `after_s` on it may grow by at most `max_growth` (0.05: 5%).
struct MemoryExpectation {
  double every_s = 600.0;
  double after_s = 3600.0;
  double max_growth = 0.05;
  SourcePosition where;
};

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
  SourcePosition where;

  std::string name() const;  // "mcl.success_rate", "dead_reckoning.ate_rmse_m.mean"
};

// When to take a snapshot: at a time, at the end, or every so often.
struct SnapshotRequest {
  enum class Kind { kAt, kEnd, kEvery };
  Kind kind = Kind::kEnd;
  double time_s = 0.0;  // kAt: the time; kEvery: the interval
};

// The robot picked up and set down elsewhere (§5's kidnapped robot): a world
// event, unseen by the estimators except through what their sensors read.
struct Kidnapping {
  double at_s = 0.0;
  Pose2 X_map_base_to;
  SourcePosition where;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_file;
  WorldDescription world;  // with the scenario's surface overrides applied
  RobotDescription robot;
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  Pose2 X_map_base_start;
  PhysicsSettings physics;
  ControllerSettings controller;
  double encoder_period_s = 0.01;  // Pioneer II: every 10 ms
  EncoderNoise encoder_noise;
  // `encoders.model`: odometry that errs exactly as the seed's model says, in
  // place of the wheels' noise (sim/model_odometry_encoders.h).
  std::optional<ModelOdometrySettings> model_odometry;
  RobotBuildErrors robot_errors;
  // `odometry_calibration:` the robot's odometry as calibrated (UMBmark's
  // per-wheel scales and its wheelbase): what the controller and every
  // estimator take the wheels to be, over the URDF's nominal geometry.
  double odometry_left_wheel_scale = 1.0;
  double odometry_right_wheel_scale = 1.0;
  double odometry_wheel_separation_scale = 1.0;
  double record_period_s = 0.1;
  std::vector<ScriptCommand> commands;
  std::vector<EstimatorConfig> estimators;
  std::vector<Expectation> expectations;
  std::vector<SweepExpectation> sweep_expectations;
  std::uint64_t sweep_seed_count = 0;  // expect_sweep.seeds: sweeps default to seeds 1..this (0: unset)
  std::optional<MemoryExpectation> memory_expectation;  // expect_memory (soak runs)
  std::optional<std::size_t> repeat_commands_from;      // repeat_commands.from (CommandScript)
  SonarSettings sonar;
  std::vector<SnapshotRequest> snapshots;
  std::vector<Kidnapping> kidnappings;  // in time order
  SnapshotOptions snapshot_options;

  // The URDF's nominal geometry with odometry_calibration applied.
  DiffDriveGeometry odometry_geometry() const;

  // Periods as whole numbers of physics steps (validated on load).
  std::int64_t steps_per_encoder_sample() const;
  std::int64_t steps_per_control_update() const;
  std::int64_t steps_per_record() const;
  std::int64_t steps_per_sonar_slot() const;
  std::int64_t total_steps() const;
};

// Loads and validates a scenario and the world and robot it names; throws
// ConfigError with file, line, column and field. `seed_override` replaces the
// file's seed (the command line's --seed); `overrides` replace keys of the file
// before validation (--set, --grid), and an error in an overriding value names
// the override instead of a line.
Scenario load_scenario(const std::string& path, std::optional<std::uint64_t> seed_override = {},
                       const std::vector<ScenarioOverride>& overrides = {});

// For log replay (sim/log_replay.h): the scenario keys of a replay config
// (name, robot, world (optional there), start, sonar, record, estimators,
// expect, expect_sweep, snapshots), from a document whose replay-only keys the
// caller has read and taken out and whose duration_s it has set from the log.
// Keys only a simulation has (commands, kidnap, robot_errors, physics,
// controller, encoders, surfaces) are errors; `seed` seeds the sampled
// estimators, as in a run.
Scenario read_replay_scenario(YAML::Node yaml, const std::string& path);

}  // namespace driftlab
