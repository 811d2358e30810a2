// SPDX-License-Identifier: Apache-2.0
// A scenario: everything one headless simulated run needs, loaded from
// scenarios/*.yaml and validated (see docs/reference.md for every key, its unit and
// default). It is the estimation setup a replay shares (sim/session/) plus the
// simulation: the physics, the controller and its command script, the
// encoders, the robot as built, and the world's events. Paths inside a
// scenario are relative to the scenario file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/config/config_error.h"
#include "sim/config/scenario_overrides.h"
#include "sim/physics/command_script.h"
#include "sim/physics/drive_controller.h"
#include "sim/physics/model_odometry_encoders.h"
#include "sim/physics/physics_settings.h"
#include "sim/physics/wheel_encoders.h"
#include "sim/session/estimation_setup.h"

namespace driftlab {

// A bound on a long run's memory (`expect_memory:`): resident memory is
// sampled every `every_s` of simulated time, and from the first sample at or
// after `after_s` on it may grow by at most `max_growth` (0.05: 5%).
struct MemoryExpectation {
  double every_s = 600.0;
  double after_s = 3600.0;
  double max_growth = 0.05;
  SourcePosition where;
};

// The robot picked up and set down elsewhere (§5's kidnapped robot): a world
// event, unseen by the estimators except through what their sensors read.
struct Kidnapping {
  double at_s = 0.0;
  Pose2 X_map_base_to;
  SourcePosition where;     // the entry
  SourcePosition to_where;  // its `to:`
};

struct Scenario : EstimationSetup {
  PhysicsSettings physics;
  ControllerSettings controller;
  double encoder_period_s = 0.01;  // Pioneer II: every 10 ms
  EncoderNoise encoder_noise;
  // `encoders.model`: odometry that errs exactly as the notes' model says, in
  // place of the wheels' noise (sim/physics/model_odometry_encoders.h).
  std::optional<ModelOdometrySettings> model_odometry;
  RobotBuildErrors robot_errors;
  std::vector<ScriptCommand> commands;
  std::optional<MemoryExpectation> memory_expectation;  // expect_memory (soak runs)
  std::optional<std::size_t> repeat_commands_from;      // repeat_commands.from (CommandScript)
  std::vector<Kidnapping> kidnappings;  // in time order

  // Periods as whole numbers of physics steps (validated on load).
  std::int64_t steps_per_encoder_sample() const;
  std::int64_t steps_per_control_update() const;
  std::int64_t steps_per_record() const;
  std::int64_t steps_per_sonar_slot() const;
  std::int64_t steps_per_laser_scan() const;  // the URDF's laser period; the laser must be there
  std::int64_t total_steps() const;
};

// Loads and validates a scenario and the world and robot it names; throws
// ConfigError with file, line, column and field. `seed_override` replaces the
// file's seed (the command line's --seed); `overrides` replace keys of the file
// before validation (--set, --grid), and an error in an overriding value names
// the override instead of a line. `path` may be a name, a scenario that
// DRIFTLAB_PATH or driftlab ships (`office_global`: shipped_data.h).
Scenario load_scenario(const std::string& path, std::optional<std::uint64_t> seed_override = {},
                       const std::vector<ScenarioOverride>& overrides = {});

}  // namespace driftlab
