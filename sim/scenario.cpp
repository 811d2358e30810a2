#include "sim/scenario.h"

#include <cctype>
#include <cmath>
#include <filesystem>

#include "estimators/free_space.h"
#include "estimators/trajectory_metrics.h"
#include "sim/world_map.h"
#include "sim/yaml_reader.h"

namespace driftlab {

namespace {

// A kidnapped robot is set down with its centre this far from every surface
// (the Pioneer's half-width is 0.19 m).
constexpr double kKidnapClearance_m = 0.2;

std::int64_t whole_steps(double period_s, double step_s) {
  return static_cast<std::int64_t>(std::llround(period_s / step_s));
}

bool is_whole_multiple(double period_s, double step_s) {
  const double ratio = period_s / step_s;
  const double rounded = std::round(ratio);
  return rounded >= 1.0 && std::abs(ratio - rounded) <= 1e-6 * rounded;
}

// Every period must be a whole number of physics steps, so that events fall on
// steps; records must follow an encoder update, so that every estimate is current.
void check_periods(YamlMap& root, const Scenario& s) {
  const auto where = [&](const char* key) { return root.has(key) ? key : "physics"; };
  if (!is_whole_multiple(1.0 / s.controller.rate_hz, s.physics.step_s)) {
    root.fail(where("controller"), "rate_hz: the control period 1/rate_hz must be a whole multiple of physics.step_s (" +
                                       std::to_string(s.physics.step_s) + " s)");
  }
  if (!is_whole_multiple(s.encoder_period_s, s.physics.step_s)) {
    root.fail(where("encoders"), "period_s must be a whole multiple of physics.step_s (" +
                                     std::to_string(s.physics.step_s) + " s), got " + std::to_string(s.encoder_period_s));
  }
  if (!is_whole_multiple(s.record_period_s, s.encoder_period_s)) {
    root.fail(where("record"), "period_s must be a whole multiple of encoders.period_s (" +
                                   std::to_string(s.encoder_period_s) + " s), got " + std::to_string(s.record_period_s));
  }
}

std::string resolve(const std::string& scenario_path, const std::string& relative) {
  const std::filesystem::path base = std::filesystem::path(scenario_path).parent_path();
  return (base / relative).lexically_normal().string();
}

void read_physics(YamlMap map, PhysicsSettings* physics) {
  physics->step_s = map.number("step_s", physics->step_s, {1e-5, 0.1, false});
  physics->solver_iterations =
      static_cast<int>(map.integer("solver_iterations", physics->solver_iterations, 1));
  const std::string solver = map.string("solver", "dantzig");
  if (solver == "dantzig") {
    physics->solver = ConstraintSolverKind::kDantzig;
  } else if (solver == "sequential_impulse") {
    physics->solver = ConstraintSolverKind::kSequentialImpulse;
  } else {
    map.fail("solver", "must be 'dantzig' or 'sequential_impulse', got '" + solver + "'");
  }
  map.finish();
}

void read_controller(YamlMap map, ControllerSettings* c) {
  c->rate_hz = map.number("rate_hz", c->rate_hz, kPositive);
  c->max_speed_m_s = map.number("max_speed_m_s", c->max_speed_m_s, kPositive);
  c->max_rot_speed_rad_s = map.number("max_rot_speed_rad_s", c->max_rot_speed_rad_s, kPositive);
  c->accel_m_s2 = map.number("accel_m_s2", c->accel_m_s2, kPositive);
  c->rot_accel_rad_s2 = map.number("rot_accel_rad_s2", c->rot_accel_rad_s2, kPositive);
  c->position_tolerance_m = map.number("position_tolerance_m", c->position_tolerance_m, kPositive);
  c->heading_tolerance_rad = map.number("heading_tolerance_rad", c->heading_tolerance_rad, kPositive);
  map.finish();
}

ScriptCommand read_command(YamlMap entry, const WorldDescription& world) {
  ScriptCommand command;
  command.where = position_of(entry.node(), entry.file());
  const bool has_at = entry.has("at"), has_after = entry.has("after");
  if (has_at == has_after) entry.fail("at", "exactly one of 'at' (a time in s) or 'after: previous' is required");
  if (has_at) {
    command.trigger = ScriptCommand::Trigger::kAtTime;
    command.at_s = entry.required_number("at", kNonNegative);
  } else {
    command.trigger = ScriptCommand::Trigger::kAfterPrevious;
    if (entry.required_string("after") != "previous") entry.fail("after", "must be 'previous'");
  }
  command.delay_s = entry.number("delay", 0.0, kNonNegative);

  const char* translation_keys[] = {"speed", "move"};
  const char* rotation_keys[] = {"rotate", "turn", "turnto"};
  for (int i = 0; i < 2; ++i) {
    if (!entry.has(translation_keys[i])) continue;
    if (command.translation) entry.fail(translation_keys[i], "conflicts with another translation command in the same entry");
    command.translation = TranslationCommand{i == 0 ? TranslationCommand::Kind::kSpeed : TranslationCommand::Kind::kMove,
                                             entry.required_number(translation_keys[i])};
  }
  for (int i = 0; i < 3; ++i) {
    if (!entry.has(rotation_keys[i])) continue;
    if (command.rotation) entry.fail(rotation_keys[i], "conflicts with another rotation command in the same entry");
    const RotationCommand::Kind kinds[] = {RotationCommand::Kind::kRotate, RotationCommand::Kind::kTurn,
                                           RotationCommand::Kind::kTurnTo};
    command.rotation = RotationCommand{kinds[i], entry.required_number(rotation_keys[i])};
  }
  if (entry.has("goto")) {
    if (command.translation || command.rotation) entry.fail("goto", "cannot be combined with other commands");
    YamlMap go_to = entry.map("goto");
    GotoCommand goal;
    goal.artifact = go_to.required_string("artifact");
    const Artifact* artifact = world.find_artifact(goal.artifact);
    if (!artifact) go_to.fail("artifact", "names '" + goal.artifact + "', which world '" + world.name + "' does not have");
    if (go_to.has("offset")) {
      const auto offset = go_to.required_vec3("offset");
      goal.X_artifact_goal = {offset[0], offset[1], wrap_angle(offset[2])};
    }
    goal.X_map_goal = artifact->pose.compose(goal.X_artifact_goal);  // §6.1.4: from the artifact's frame
    goal.estimator = go_to.string("estimator", "");
    go_to.finish();
    command.go_to = goal;
  }
  if (entry.has("stop")) {
    if (!entry.boolean("stop", false)) entry.fail("stop", "must be true when given");
    if (command.translation || command.rotation || command.go_to) entry.fail("stop", "cannot be combined with other commands");
    command.translation = TranslationCommand{TranslationCommand::Kind::kSpeed, 0.0};
    command.rotation = RotationCommand{RotationCommand::Kind::kRotate, 0.0};
  }
  if (!command.translation && !command.rotation && !command.go_to) {
    throw ConfigError(command.where, entry.path() + " needs a command: speed, move, rotate, turn, turnto, goto or stop");
  }
  entry.finish();
  return command;
}

OdometryCorrection read_correction(YamlMap map) {
  OdometryCorrection c;
  c.distance_scale = map.number("distance_scale", 1.0, kPositive);
  c.turn_scale = map.number("turn_scale", 1.0, kPositive);
  c.drift_rad_per_m = map.number("drift_rad_per_m", 0.0);
  map.finish();
  return c;
}

OdometryErrorModel read_error_model(YamlMap map) {
  OdometryErrorModel m;
  m.k_range_m2_per_m = map.required_number("k_range_m2_per_m", kNonNegative);
  m.k_turn_rad2_per_rad = map.required_number("k_turn_rad2_per_rad", kNonNegative);
  m.k_drift_rad2_per_m = map.required_number("k_drift_rad2_per_m", kNonNegative);
  map.finish();
  return m;
}

EstimatorConfig read_estimator(const std::string& name, YamlMap& parent, const SonarSettings& sonar) {
  // The name becomes a file name (<name>.tum) and a CSV column prefix.
  bool safe = !name.empty() && name != "truth" && name != kGoalsExpectationKey;
  for (const char c : name) safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!safe) parent.fail(name, "is not a usable estimator name (letters, digits and '_' only; not 'truth' or 'goals')");
  YamlMap map = parent.map(name);
  EstimatorConfig config;
  config.name = name;
  const std::string type = map.string("type", name);
  if (type == "dead_reckoning") {
    config.type = EstimatorConfig::Type::kDeadReckoning;
  } else if (type == "gaussian") {
    config.type = EstimatorConfig::Type::kGaussian;
  } else if (type == "samples") {
    config.type = EstimatorConfig::Type::kSamples;
  } else if (type == "mcl") {
    config.type = EstimatorConfig::Type::kMcl;
  } else {
    map.fail("type", "must be 'dead_reckoning', 'gaussian', 'samples' or 'mcl', got '" + type + "'");
  }
  if (map.has("correction")) config.correction = read_correction(map.map("correction"));
  if (config.type == EstimatorConfig::Type::kDeadReckoning) {
    const std::string integration = map.string("integration", "straight_then_turn");
    if (integration == "straight_then_turn") {
      config.integration = OdometryIntegration::kStraightThenTurn;
    } else if (integration == "arc") {
      config.integration = OdometryIntegration::kArc;
    } else {
      map.fail("integration", "must be 'straight_then_turn' or 'arc', got '" + integration + "'");
    }
  } else {
    config.error_model = read_error_model(map.map("error_model"));
  }
  if (config.type == EstimatorConfig::Type::kSamples || config.type == EstimatorConfig::Type::kMcl) {
    config.samples.count = static_cast<std::size_t>(map.integer("count", 1000, 2));
    config.samples.update_distance_m = map.number("update_distance_m", config.samples.update_distance_m, kNonNegative);
    config.samples.update_angle_rad = map.number("update_angle_rad", config.samples.update_angle_rad, kNonNegative);
  }
  if (config.type == EstimatorConfig::Type::kMcl) {
    // The filter's sonar model: the simulated sonar's, with a uniform share,
    // unless the scenario says otherwise (set wrong on purpose, say).
    MclSettings& m = config.mcl;
    m.sonar_model = sonar.model;
    m.sonar_model.uniform_weight = 0.05;
    m.cone_half_angle_rad = sonar.cone_half_angle_rad;
    m.rays_per_cone = sonar.rays_per_cone;
    if (map.has("sonar_model")) {
      YamlMap sm = map.map("sonar_model");
      SonarModelParameters& p = m.sonar_model;
      p.range_sigma_m = sm.number("range_sigma_m", p.range_sigma_m, kPositive);
      p.false_positive_rate_per_m = sm.number("false_positive_rate_per_m", p.false_positive_rate_per_m, kNonNegative);
      p.multi_reflection_rate_per_m = sm.number("multi_reflection_rate_per_m", p.multi_reflection_rate_per_m, kNonNegative);
      p.beta_at_zero = sm.number("beta_at_zero", p.beta_at_zero, {0.0, 1.0, false});
      p.beta_slope_per_m = sm.number("beta_slope_per_m", p.beta_slope_per_m);
      p.uniform_weight = sm.number("uniform_weight", p.uniform_weight, {0.0, 1.0, false});
      sm.finish();
    }
    m.resample_ess_fraction = map.number("resample_ess_fraction", m.resample_ess_fraction, {0.0, 1.0, false});
    m.roughening = map.number("roughening", m.roughening, kNonNegative);
    m.global = map.boolean("global", m.global);
    m.clearance_m = map.number("clearance_m", m.clearance_m, kNonNegative);
    if (map.has("recovery")) {
      YamlMap recovery = map.map("recovery");
      const std::string method = recovery.string("method", "consistency_test");
      if (method == "consistency_test") {
        m.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
        m.recovery_window_readings = recovery.number("window_readings", m.recovery_window_readings, {2.0, 1e6, false});
        m.recovery_z = recovery.number("z", m.recovery_z, kPositive);
        m.recovery_slow_window_readings =
            recovery.number("slow_window_readings", m.recovery_slow_window_readings, {2.0, 1e6, false});
        m.recovery_slow_z = recovery.number("slow_z", m.recovery_slow_z, kPositive);
        m.recovery_injected_share = recovery.number("injected_share", m.recovery_injected_share, {0.0, 1.0, true});
        m.recovery_spread_m = recovery.number("spread_m", m.recovery_spread_m, kPositive);
      } else if (method == "augmented_mcl") {
        m.recovery = MclSettings::RecoveryMethod::kAugmentedMcl;
        m.recovery_alpha_slow = recovery.number("alpha_slow", m.recovery_alpha_slow, {0.0, 1.0, true});
        m.recovery_alpha_fast = recovery.number("alpha_fast", m.recovery_alpha_fast, {0.0, 1.0, true});
        m.recovery_ratio_threshold = recovery.number("ratio_threshold", m.recovery_ratio_threshold, {0.0, 1.0, true});
        if (!(m.recovery_alpha_fast > m.recovery_alpha_slow)) {
          recovery.fail("alpha_fast", "must be larger than alpha_slow");
        }
      } else if (method != "none") {
        recovery.fail("method", "must be 'consistency_test', 'augmented_mcl' or 'none', got '" + method + "'");
      }
      recovery.finish();
    }
  }
  map.finish();
  return config;
}

}  // namespace

const std::vector<std::string>& goal_metric_names() {
  static const std::vector<std::string> kNames = {"max_position_error_m", "max_heading_error_rad"};
  return kNames;
}

DiffDriveGeometry Scenario::odometry_geometry() const {
  DiffDriveGeometry geometry = robot.nominal_geometry();
  geometry.left_wheel_scale = odometry_left_wheel_scale;
  geometry.right_wheel_scale = odometry_right_wheel_scale;
  geometry.wheel_separation_m *= odometry_wheel_separation_scale;
  return geometry;
}

std::int64_t Scenario::steps_per_encoder_sample() const { return whole_steps(encoder_period_s, physics.step_s); }
std::int64_t Scenario::steps_per_control_update() const { return whole_steps(1.0 / controller.rate_hz, physics.step_s); }
std::int64_t Scenario::steps_per_record() const { return whole_steps(record_period_s, physics.step_s); }
std::int64_t Scenario::steps_per_sonar_slot() const { return whole_steps(sonar.slot_s, physics.step_s); }
std::int64_t Scenario::total_steps() const { return whole_steps(duration_s, physics.step_s); }

std::string SweepExpectation::name() const {
  switch (kind) {
    case Kind::kSuccessRate: return estimator + ".success_rate";
    case Kind::kConvergedRate: return estimator + ".converged_rate";
    case Kind::kNeesConsistent: return estimator + ".nees_consistent";
    case Kind::kMetric: return estimator + "." + metric + "." + statistic;
  }
  return estimator;
}

namespace {

// `{min: a, max: b}`, either or both, within [low, high].
void read_bounds(YamlMap bounds, SweepExpectation* e, const NumberRule& rule) {
  if (bounds.has("min")) e->min = bounds.required_number("min", rule);
  if (bounds.has("max")) e->max = bounds.required_number("max", rule);
  if (!e->min && !e->max) bounds.fail("max", "a bound needs 'min', 'max' or both");
  if (e->min && e->max && *e->min > *e->max) bounds.fail("min", "must not exceed max");
  bounds.finish();
}

void read_sweep_expectations(YamlMap block, Scenario* s) {
  for (const std::string& key : block.keys()) {
    if (key == "seeds") {
      s->sweep_seed_count = static_cast<std::uint64_t>(block.integer("seeds", 0, 2));
      continue;
    }
    const EstimatorConfig* config = nullptr;
    for (const auto& c : s->estimators) {
      if (c.name == key) config = &c;
    }
    if (!config) block.fail(key, "is not one of this scenario's estimators (nor 'seeds')");
    YamlMap claims = block.map(key);
    for (const std::string& quantity : claims.keys()) {
      SweepExpectation e;
      e.estimator = key;
      e.where = position_of(claims.value(quantity), s->source_file);
      const NumberRule rate{0.0, 1.0, false};
      if (quantity == "success_rate") {
        bool has_bounds = false;
        for (const auto& x : s->expectations) has_bounds = has_bounds || x.estimator == key;
        if (!has_bounds) claims.fail(quantity, "needs `expect:` bounds on " + key + " for a run to succeed by");
        e.kind = SweepExpectation::Kind::kSuccessRate;
        read_bounds(claims.map(quantity), &e, rate);
      } else if (quantity == "converged_rate") {
        if (config->type != EstimatorConfig::Type::kMcl) claims.fail(quantity, "applies to mcl estimators only");
        e.kind = SweepExpectation::Kind::kConvergedRate;
        read_bounds(claims.map(quantity), &e, rate);
      } else if (quantity == "nees_consistent") {
        if (config->type == EstimatorConfig::Type::kDeadReckoning) {
          claims.fail(quantity, "needs an estimator with a covariance (dead reckoning has none)");
        }
        e.kind = SweepExpectation::Kind::kNeesConsistent;
        if (!claims.boolean(quantity, true)) claims.fail(quantity, "can only be claimed true (leave it out otherwise)");
      } else {
        bool known = false;
        for (const auto& name : TrajectoryMetrics::names()) known = known || name == quantity;
        if (!known) {
          claims.fail(quantity, "is not success_rate, converged_rate, nees_consistent or a metric (see the README's list)");
        }
        YamlMap statistics = claims.map(quantity);
        for (const std::string& statistic : statistics.keys()) {
          if (statistic != "mean" && statistic != "median" && statistic != "p5" && statistic != "p95") {
            statistics.fail(statistic, "must be mean, median, p5 or p95");
          }
          SweepExpectation m = e;
          m.kind = SweepExpectation::Kind::kMetric;
          m.metric = quantity;
          m.statistic = statistic;
          m.where = position_of(statistics.value(statistic), s->source_file);
          read_bounds(statistics.map(statistic), &m, kAnyNumber);
          s->sweep_expectations.push_back(m);
        }
        statistics.finish();
        continue;
      }
      s->sweep_expectations.push_back(e);
    }
    claims.finish();
  }
  block.finish();
}

// `replay`: a log replay's config (see sim/log_replay.h): no world needed,
// and nothing that only a simulation does.
Scenario read_scenario(YAML::Node yaml, const std::string& path, std::optional<std::uint64_t> seed_override,
                       bool replay) {
  Scenario s;
  s.source_file = path;
  YamlMap root(yaml, path, "");
  if (replay) {
    for (const char* key : {"commands", "repeat_commands", "kidnap", "robot_errors", "physics", "controller",
                            "encoders", "surfaces", "expect_memory"}) {
      if (root.has(key)) root.fail(key, "belongs to a simulation: a replay's robot did what its log says");
    }
  }
  s.name = root.string("name", std::filesystem::path(path).stem().string());
  // The name becomes part of the default run folder's path.
  bool safe_name = s.name[0] != '.';
  for (const char c : s.name) safe_name = safe_name && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!safe_name) root.fail("name", "must use letters, digits, '_', '-' and '.' only, and not start with '.'");
  s.description = root.string("description", "");

  // World and robot first: later keys refer to them.
  const std::string robot_file = resolve(path, root.required_string("robot"));
  if (!replay || root.has("world")) s.world = load_world(resolve(path, root.required_string("world")));
  s.robot = load_robot(robot_file);

  s.seed = static_cast<std::uint64_t>(root.integer("seed", 1, 0));
  if (seed_override) s.seed = *seed_override;
  s.duration_s = root.required_number("duration_s", kPositive);

  if (root.has("start")) {
    YamlMap start = root.map("start");
    s.X_map_base_start = {start.number("x", 0.0), start.number("y", 0.0), wrap_angle(start.number("theta", 0.0))};
    start.finish();
  }

  if (root.has("surfaces")) {
    YamlMap surfaces = root.map("surfaces");
    for (const std::string& name : surfaces.keys()) {
      const std::size_t index = s.world.find_surface(name);
      if (index == s.world.surfaces.size()) {
        surfaces.fail(name, "is not a surface of world '" + s.world.name + "'");
      }
      YamlMap entry = surfaces.map(name);
      s.world.surfaces[index].friction = entry.number("friction", s.world.surfaces[index].friction, kNonNegative);
      entry.finish();
    }
  }

  if (root.has("physics")) read_physics(root.map("physics"), &s.physics);
  if (root.has("controller")) read_controller(root.map("controller"), &s.controller);

  if (root.has("encoders")) {
    YamlMap encoders = root.map("encoders");
    s.encoder_period_s = encoders.number("period_s", s.encoder_period_s, kPositive);
    s.encoder_noise.wheel_noise_m2_per_m =
        encoders.number("wheel_noise_m2_per_m", s.encoder_noise.wheel_noise_m2_per_m, kNonNegative);
    if (encoders.has("model")) {
      if (encoders.has("wheel_noise_m2_per_m")) {
        encoders.fail("model", "replaces the wheels' noise: give model or wheel_noise_m2_per_m, not both");
      }
      YamlMap model = encoders.map("model");
      ModelOdometrySettings m;
      m.systematic.distance_scale = model.number("distance_scale", 1.0, kPositive);
      m.systematic.turn_scale = model.number("turn_scale", 1.0, kPositive);
      m.systematic.drift_rad_per_m = model.number("drift_rad_per_m", 0.0);
      m.error_model.k_range_m2_per_m = model.required_number("k_range_m2_per_m", kNonNegative);
      m.error_model.k_turn_rad2_per_rad = model.required_number("k_turn_rad2_per_rad", kNonNegative);
      m.error_model.k_drift_rad2_per_m = model.required_number("k_drift_rad2_per_m", kNonNegative);
      model.finish();
      s.model_odometry = m;
    }
    encoders.finish();
  }
  if (root.has("robot_errors")) {
    YamlMap errors = root.map("robot_errors");
    const NumberRule scale{0.5, 1.5, false};
    s.robot_errors.left_wheel_radius_scale = errors.number("left_wheel_radius_scale", 1.0, scale);
    s.robot_errors.right_wheel_radius_scale = errors.number("right_wheel_radius_scale", 1.0, scale);
    s.robot_errors.wheel_separation_scale = errors.number("wheel_separation_scale", 1.0, scale);
    errors.finish();
  }
  if (root.has("odometry_calibration")) {
    YamlMap calibration = root.map("odometry_calibration");
    const NumberRule scale{0.5, 1.5, false};
    s.odometry_left_wheel_scale = calibration.number("left_wheel_scale", 1.0, scale);
    s.odometry_right_wheel_scale = calibration.number("right_wheel_scale", 1.0, scale);
    s.odometry_wheel_separation_scale = calibration.number("wheel_separation_scale", 1.0, scale);
    calibration.finish();
  }
  if (root.has("record")) {
    YamlMap record = root.map("record");
    s.record_period_s = record.number("period_s", s.record_period_s, kPositive);
    record.finish();
  }

  const auto commands = root.sequence("commands");
  double last_at_s = 0.0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    YamlMap entry(commands[i], path, "commands[" + std::to_string(i) + "]");
    ScriptCommand command = read_command(entry, s.world);
    if (command.trigger == ScriptCommand::Trigger::kAtTime) {
      if (command.at_s < last_at_s) {
        throw ConfigError(command.where, "commands[" + std::to_string(i) + "].at must not be earlier than an earlier entry's (" +
                                             std::to_string(last_at_s) + " s)");
      }
      last_at_s = command.at_s;
    }
    s.commands.push_back(command);
  }
  if (root.has("repeat_commands")) {
    YamlMap repeat = root.map("repeat_commands");
    const std::int64_t from = repeat.integer("from", 0, 0);
    if (from >= static_cast<std::int64_t>(s.commands.size())) {
      repeat.fail("from", "must name one of the " + std::to_string(s.commands.size()) + " commands (0-based), got " +
                              std::to_string(from));
    }
    for (std::size_t i = static_cast<std::size_t>(from); i < s.commands.size(); ++i) {
      if (s.commands[i].trigger != ScriptCommand::Trigger::kAfterPrevious) {
        throw ConfigError(s.commands[i].where, "commands[" + std::to_string(i) +
                                                   "] repeats (repeat_commands.from is " + std::to_string(from) +
                                                   "), so it must be `after: previous`, paced by the motion before it");
      }
    }
    repeat.finish();
    s.repeat_commands_from = static_cast<std::size_t>(from);
  }

  if (root.has("sonar")) {
    YamlMap sonar = root.map("sonar");
    SonarSettings& so = s.sonar;
    so.enabled = sonar.boolean("enabled", true);
    so.slot_s = sonar.number("slot_s", so.slot_s, kPositive);
    if (!is_whole_multiple(so.slot_s, s.physics.step_s)) sonar.fail("slot_s", "must be a whole multiple of physics.step_s");
    so.cone_half_angle_rad = sonar.number("cone_half_angle_rad", so.cone_half_angle_rad, {0.0, M_PI / 2.0, false});
    so.rays_per_cone = static_cast<int>(sonar.integer("rays_per_cone", so.rays_per_cone, 1));
    SonarModelParameters& m = so.model;
    m.max_range_m = sonar.number("max_range_m", m.max_range_m, kPositive);
    m.min_range_m = sonar.number("min_range_m", m.min_range_m, {0.0, m.max_range_m, false});
    if (!(m.min_range_m < m.max_range_m)) sonar.fail("min_range_m", "must be below max_range_m");
    m.range_sigma_m = sonar.number("range_sigma_m", m.range_sigma_m, kPositive);
    m.false_positive_rate_per_m = sonar.number("false_positive_rate_per_m", m.false_positive_rate_per_m, kNonNegative);
    m.multi_reflection_rate_per_m = sonar.number("multi_reflection_rate_per_m", m.multi_reflection_rate_per_m, kNonNegative);
    m.beta_at_zero = sonar.number("beta_at_zero", m.beta_at_zero, {0.0, 1.0, false});
    m.beta_slope_per_m = sonar.number("beta_slope_per_m", m.beta_slope_per_m);
    m.reflection_limit_rad = sonar.number("reflection_limit_rad", m.reflection_limit_rad, {0.0, M_PI / 2.0, true});
    sonar.finish();
    if (s.robot.sonars.empty()) root.fail("sonar", "needs a robot whose URDF names sonar transducers");
  }
  YamlMap estimators = root.map("estimators");
  for (const std::string& name : estimators.keys()) s.estimators.push_back(read_estimator(name, estimators, s.sonar));
  if (s.estimators.empty()) root.fail("estimators", "must name at least one estimator");
  for (const auto& config : s.estimators) {
    if (config.type == EstimatorConfig::Type::kMcl && !s.sonar.enabled) {
      root.fail("estimators", config.name + ": an mcl estimator needs the robot's sonars (a `sonar:` block)");
    }
    if (config.type == EstimatorConfig::Type::kMcl && replay && !root.has("world")) {
      root.fail("estimators", config.name + ": an mcl estimator needs a `world:`, the map it localizes in");
    }
  }
  for (const ScriptCommand& command : s.commands) {
    if (!command.go_to || command.go_to->estimator.empty()) continue;
    bool known = false;
    for (const auto& config : s.estimators) known = known || config.name == command.go_to->estimator;
    if (!known) {
      throw ConfigError(command.where, "goto.estimator '" + command.go_to->estimator + "' is not one of this scenario's estimators");
    }
  }

  if (root.has("expect")) {
    YamlMap expect = root.map("expect");
    for (const std::string& estimator : expect.keys()) {
      // `goals` is the reserved key for the goto commands' goal errors.
      const bool goals = estimator == kGoalsExpectationKey;
      bool known = goals;
      for (const auto& config : s.estimators) known = known || config.name == estimator;
      if (!known) expect.fail(estimator, "is not one of this scenario's estimators (nor 'goals')");
      YamlMap metrics = expect.map(estimator);
      for (const std::string& metric : metrics.keys()) {
        bool metric_known = false;
        for (const auto& name : goals ? goal_metric_names() : TrajectoryMetrics::names()) {
          metric_known = metric_known || name == metric;
        }
        if (!metric_known) metrics.fail(metric, "is not a metric (see the README's list)");
        YamlMap bounds = metrics.map(metric);
        Expectation expectation;
        expectation.estimator = estimator;
        expectation.metric = metric;
        expectation.where = position_of(bounds.node(), path);
        if (bounds.has("min")) expectation.min = bounds.required_number("min");
        if (bounds.has("max")) expectation.max = bounds.required_number("max");
        if (!expectation.min && !expectation.max) bounds.fail("max", "an expectation needs 'min', 'max' or both");
        if (expectation.min && expectation.max && *expectation.min > *expectation.max) {
          bounds.fail("min", "must not exceed max");
        }
        bounds.finish();
        s.expectations.push_back(expectation);
      }
    }
  }
  if (root.has("expect_sweep")) read_sweep_expectations(root.map("expect_sweep"), &s);
  if (root.has("expect_memory")) {
    MemoryExpectation e;
    e.where = position_of(root.value("expect_memory"), path);
    YamlMap memory = root.map("expect_memory");
    e.every_s = memory.number("every_s", e.every_s, kPositive);
    e.after_s = memory.number("after_s", e.after_s, kNonNegative);
    e.max_growth = memory.required_number("max_growth", kNonNegative);
    if (e.after_s + e.every_s > s.duration_s) {
      memory.fail("after_s", "needs a run longer than after_s + every_s (" + std::to_string(e.after_s + e.every_s) +
                                 " s) to see any growth; duration_s is " + std::to_string(s.duration_s));
    }
    memory.finish();
    s.memory_expectation = e;
  }
  const auto kidnappings = root.sequence("kidnap");
  std::optional<FreeSpace> free_space;  // built only when a kidnapping needs checking
  for (std::size_t i = 0; i < kidnappings.size(); ++i) {
    YamlMap entry(kidnappings[i], path, "kidnap[" + std::to_string(i) + "]");
    Kidnapping kidnapping;
    kidnapping.where = position_of(entry.node(), entry.file());
    kidnapping.at_s = entry.required_number("at", {0.0, s.duration_s, false});
    YamlMap to = entry.map("to");
    kidnapping.X_map_base_to = {to.required_number("x"), to.required_number("y"), wrap_angle(to.number("theta", 0.0))};
    // Set down inside a wall, Bullet would throw the robot out of it.
    if (!free_space) free_space.emplace(build_map(s.world), 0.05, kKidnapClearance_m);
    if (!free_space->is_free({kidnapping.X_map_base_to.x_m, kidnapping.X_map_base_to.y_m})) {
      entry.fail("to", "must be a free place: at least 0.2 m from every wall and box, inside the world's walls");
    }
    to.finish();
    entry.finish();
    if (!s.kidnappings.empty() && kidnapping.at_s < s.kidnappings.back().at_s) {
      entry.fail("at", "kidnappings must be listed in time order");
    }
    s.kidnappings.push_back(kidnapping);
  }
  const auto snapshots = root.sequence("snapshots");
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    YamlMap entry(snapshots[i], path, "snapshots[" + std::to_string(i) + "]");
    SnapshotRequest request;
    if (entry.has("at") == entry.has("every")) entry.fail("at", "exactly one of 'at' (a time in s, or 'end') or 'every' is required");
    if (entry.has("every")) {
      request.kind = SnapshotRequest::Kind::kEvery;
      request.time_s = entry.required_number("every", kPositive);
      // Each frame stays in memory until the run folder is written.
      constexpr double kMostFrames = 1000.0;
      if (s.duration_s / request.time_s > kMostFrames) {
        entry.fail("every", "would take " + std::to_string(static_cast<long long>(s.duration_s / request.time_s)) +
                                " snapshots; at most 1000 per run");
      }
    } else if (entry.value("at").IsScalar() && entry.value("at").Scalar() == "end") {
      request.kind = SnapshotRequest::Kind::kEnd;
    } else {
      request.kind = SnapshotRequest::Kind::kAt;
      request.time_s = entry.required_number("at", {0.0, s.duration_s, false});
    }
    entry.finish();
    s.snapshots.push_back(request);
  }
  if (root.has("snapshot")) {
    YamlMap options = root.map("snapshot");
    s.snapshot_options.width_px = static_cast<int>(options.integer("width", s.snapshot_options.width_px, 16));
    s.snapshot_options.height_px = static_cast<int>(options.integer("height", s.snapshot_options.height_px, 16));
    if (s.snapshot_options.width_px > 8192 || s.snapshot_options.height_px > 8192) options.fail("width", "must be at most 8192");
    const std::string view = options.string("view", "map");
    if (view == "map") {
      s.snapshot_options.view = SnapshotView::kMap;
    } else if (view == "robot") {
      s.snapshot_options.view = SnapshotView::kRobot;
    } else {
      options.fail("view", "must be 'map' or 'robot', got '" + view + "'");
    }
    s.snapshot_options.robot_view_span_m = options.number("robot_view_span_m", s.snapshot_options.robot_view_span_m, kPositive);
    options.finish();
  }
  root.finish();
  if (!replay) check_periods(root, s);  // a replay's periods are its log's
  return s;
}

}  // namespace

Scenario read_replay_scenario(YAML::Node yaml, const std::string& path) { return read_scenario(yaml, path, {}, true); }

Scenario load_scenario(const std::string& path, std::optional<std::uint64_t> seed_override,
                       const std::vector<ScenarioOverride>& overrides) {
  YAML::Node yaml = load_yaml_file(path);
  apply_overrides(yaml, overrides, path);
  try {
    return read_scenario(yaml, path, seed_override, false);
  } catch (const ConfigError& e) {
    // Overriding nodes have no position: such an error is about an override.
    if (overrides.empty() || e.where().file != path || e.where().line != 0) throw;
    const std::string message = std::string(e.what()).substr(format_position(e.where()).size() + 2);
    std::string named;
    for (const ScenarioOverride& o : overrides) {
      const std::string last = o.key.substr(o.key.rfind('.') + 1);
      if (message.find(last) != std::string::npos) named += (named.empty() ? "" : ", ") + ("--set " + o.describe());
    }
    if (named.empty()) {
      for (const ScenarioOverride& o : overrides) named += (named.empty() ? "" : ", ") + ("--set " + o.describe());
    }
    throw ConfigError({path + ", " + named, 0, 0}, message);
  }
}

}  // namespace driftlab
