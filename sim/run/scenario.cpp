// SPDX-License-Identifier: Apache-2.0
#include "sim/run/scenario.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "estimators/free_space.h"
#include "sim/config/model_parameters.h"
#include "sim/config/shipped_data.h"
#include "sim/config/yaml_reader.h"
#include "sim/model/world_map.h"

namespace driftlab {

namespace {

// The robot's footprint must clear every wall and box by this much where it
// starts or is set down (Bullet throws a body out of one it overlaps).
constexpr double kFootprintClearance_m = 0.01;

// Whether two convex outlines (corners in order) lie more than `gap_m` apart
// along one of their edges' normals (separating axes).
bool apart(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, double gap_m) {
  for (const std::vector<Eigen::Vector2d>* outline : {&a, &b}) {
    for (std::size_t i = 0; i < outline->size(); ++i) {
      const Eigen::Vector2d edge = (*outline)[(i + 1) % outline->size()] - (*outline)[i];
      const Eigen::Vector2d normal = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
      double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
      for (const Eigen::Vector2d& p : a) a_lo = std::min(a_lo, normal.dot(p)), a_hi = std::max(a_hi, normal.dot(p));
      for (const Eigen::Vector2d& p : b) b_lo = std::min(b_lo, normal.dot(p)), b_hi = std::max(b_hi, normal.dot(p));
      if (a_lo > b_hi + gap_m || b_lo > a_hi + gap_m) return true;
    }
  }
  return false;
}

// Why the robot cannot stand at `X_map_base` in this map, or empty: its
// footprint (the URDF's chassis and wheels) overlaps or lies within 1 cm of
// a wall or a box, or it stands so far from every wall and box that the
// pictures' extent and the physics' precision are lost (a start at 1e300).
std::string placement_problem(const Map2D& map, const RobotDescription& robot, const Pose2& X_map_base) {
  const Eigen::Vector2d p(X_map_base.x_m, X_map_base.y_m);
  constexpr double kMostAway_m = 1000.0;  // from the map's outlines
  Eigen::Vector2d lo, hi;
  if (map.bounds(&lo, &hi)) {
    if ((p.array() < lo.array() - kMostAway_m).any() || (p.array() > hi.array() + kMostAway_m).any()) {
      return "lies more than 1000 m from every wall and box of the world";
    }
  } else if (p.cwiseAbs().maxCoeff() > kMostAway_m) {
    return "lies more than 1000 m from the world's origin";
  }
  std::vector<Eigen::Vector2d> footprint_map;
  for (const Eigen::Vector2d& corner : robot.footprint_base()) {
    const Pose2 at = X_map_base.compose({corner.x(), corner.y(), 0.0});
    footprint_map.emplace_back(at.x_m, at.y_m);
  }
  for (const MapRectangle& r : map.rectangles()) {
    if (!apart(footprint_map, r.corners(), kFootprintClearance_m)) {
      return "puts the robot's footprint (" + robot.name + "'s chassis and wheels) inside or within 1 cm of a wall or a box";
    }
  }
  return {};
}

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
  // The robot needs one control step to move and one encoder sample to be seen moving.
  if (1.0 / s.controller.rate_hz > s.duration_s) {
    root.fail(where("controller"), "rate_hz: the control period 1/rate_hz (" + std::to_string(1.0 / s.controller.rate_hz) +
                                       " s) is longer than the run (duration_s " + std::to_string(s.duration_s) +
                                       " s): the robot would never be driven");
  }
  if (s.encoder_period_s > s.duration_s) {
    root.fail(where("encoders"), "period_s (" + std::to_string(s.encoder_period_s) + " s) is longer than the run (duration_s " +
                                     std::to_string(s.duration_s) + " s): the encoders would never be read");
  }
  if (!is_whole_multiple(s.record_period_s, s.encoder_period_s)) {
    root.fail(where("record"), "period_s must be a whole multiple of encoders.period_s (" +
                                   std::to_string(s.encoder_period_s) + " s), got " + std::to_string(s.record_period_s));
  }
}

void read_physics(YamlMap map, PhysicsSettings* physics) {
  physics->step_s = map.number("step_s", physics->step_s, {1e-5, 0.1, false});
  physics->solver_iterations =
      static_cast<int>(map.integer("solver_iterations", physics->solver_iterations, 1, 10000));
  physics->solver = choice(map, "solver", ConstraintSolverKind::kDantzig,
                           {{"dantzig", ConstraintSolverKind::kDantzig},
                            {"sequential_impulse", ConstraintSolverKind::kSequentialImpulse}});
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

}  // namespace

std::int64_t Scenario::steps_per_encoder_sample() const { return whole_steps(encoder_period_s, physics.step_s); }
std::int64_t Scenario::steps_per_control_update() const { return whole_steps(1.0 / controller.rate_hz, physics.step_s); }
std::int64_t Scenario::steps_per_record() const { return whole_steps(record_period_s, physics.step_s); }
std::int64_t Scenario::steps_per_sonar_slot() const { return whole_steps(sonar.slot_s, physics.step_s); }
std::int64_t Scenario::steps_per_laser_scan() const { return whole_steps(1.0 / robot.laser->rate_hz, physics.step_s); }
std::int64_t Scenario::total_steps() const { return whole_steps(duration_s, physics.step_s); }

namespace {

void read_surfaces(YamlMap surfaces, WorldDescription* world) {
  for (const std::string& name : surfaces.keys()) {
    const std::size_t index = world->find_surface(name);
    if (index == world->surfaces.size()) surfaces.fail(name, "is not a surface of world '" + world->name + "'");
    YamlMap entry = surfaces.map(name);
    world->surfaces[index].friction = entry.number("friction", world->surfaces[index].friction, kNonNegative);
    entry.finish();
  }
}

void read_encoders(YamlMap encoders, Scenario* s) {
  s->encoder_period_s = encoders.number("period_s", s->encoder_period_s, kPositive);
  s->encoder_noise.wheel_noise_m2_per_m =
      // σ² of a wheel's distance per metre rolled: 1 m²/m (σ = 1 m after a metre) is already no encoder.
      encoders.number("wheel_noise_m2_per_m", s->encoder_noise.wheel_noise_m2_per_m, {0.0, 1.0, false});
  if (encoders.has("model")) {
    if (encoders.has("wheel_noise_m2_per_m")) {
      encoders.fail("model", "replaces the wheels' noise: give model or wheel_noise_m2_per_m, not both");
    }
    YamlMap model = encoders.map("model");
    ModelOdometrySettings m;
    read_odometry_correction(model, &m.systematic);
    m.error_model = read_odometry_error_model(model);
    model.finish();
    s->model_odometry = m;
  }
  encoders.finish();
}

void read_robot_errors(YamlMap errors, RobotBuildErrors* e) {
  const NumberRule scale{0.5, 1.5, false};
  e->left_wheel_radius_scale = errors.number("left_wheel_radius_scale", e->left_wheel_radius_scale, scale);
  e->right_wheel_radius_scale = errors.number("right_wheel_radius_scale", e->right_wheel_radius_scale, scale);
  e->wheel_separation_scale = errors.number("wheel_separation_scale", e->wheel_separation_scale, scale);
  errors.finish();
}

// `commands:` in time order, and `repeat_commands:`, whose commands must be paced by the motion before them.
void read_commands(YamlMap& root, Scenario* s) {
  const auto commands = root.sequence("commands");
  double last_at_s = 0.0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    YamlMap entry(commands[i], root.file(), "commands[" + std::to_string(i) + "]");
    ScriptCommand command = read_command(entry, s->world);
    if (command.trigger == ScriptCommand::Trigger::kAtTime) {
      if (command.at_s < last_at_s) {
        throw ConfigError(command.where, "commands[" + std::to_string(i) + "].at must not be earlier than an earlier entry's (" +
                                             std::to_string(last_at_s) + " s)");
      }
      last_at_s = command.at_s;
    }
    s->commands.push_back(command);
  }
  if (!root.has("repeat_commands")) return;
  YamlMap repeat = root.map("repeat_commands");
  const std::int64_t from = repeat.integer("from", 0, 0, std::numeric_limits<std::int32_t>::max());
  if (from >= static_cast<std::int64_t>(s->commands.size())) {
    repeat.fail("from", "must name one of the " + std::to_string(s->commands.size()) + " commands (0-based), got " +
                            std::to_string(from));
  }
  for (std::size_t i = static_cast<std::size_t>(from); i < s->commands.size(); ++i) {
    if (s->commands[i].trigger != ScriptCommand::Trigger::kAfterPrevious) {
      throw ConfigError(s->commands[i].where, "commands[" + std::to_string(i) + "] repeats (repeat_commands.from is " +
                                                  std::to_string(from) + "), so it must be `after: previous`, paced by the motion before it");
    }
  }
  repeat.finish();
  s->repeat_commands_from = static_cast<std::size_t>(from);
}

void read_memory_expectation(YamlMap& root, Scenario* s) {
  MemoryExpectation e;
  e.where = position_of(root.value("expect_memory"), root.file());
  YamlMap memory = root.map("expect_memory");
  e.every_s = memory.number("every_s", e.every_s, kPositive);
  e.after_s = memory.number("after_s", e.after_s, kNonNegative);
  e.max_growth = memory.required_number("max_growth", kNonNegative);
  if (e.after_s + e.every_s > s->duration_s) {
    memory.fail("after_s", "needs a run longer than after_s + every_s (" + std::to_string(e.after_s + e.every_s) +
                               " s) to see any growth; duration_s is " + std::to_string(s->duration_s));
  }
  memory.finish();
  s->memory_expectation = e;
}

void read_kidnappings(YamlMap& root, Scenario* s) {
  const auto kidnappings = root.sequence("kidnap");
  for (std::size_t i = 0; i < kidnappings.size(); ++i) {
    YamlMap entry(kidnappings[i], root.file(), "kidnap[" + std::to_string(i) + "]");
    Kidnapping kidnapping;
    kidnapping.where = position_of(entry.node(), entry.file());
    kidnapping.at_s = entry.required_number("at", {0.0, s->duration_s, false});
    kidnapping.to_where = position_of(entry.value("to"), entry.file());
    YamlMap to = entry.map("to");
    kidnapping.X_map_base_to = {to.required_number("x"), to.required_number("y"), wrap_angle(to.number("theta", 0.0))};
    to.finish();
    entry.finish();
    if (!s->kidnappings.empty() && kidnapping.at_s < s->kidnappings.back().at_s) {
      entry.fail("at", "kidnappings must be listed in time order");
    }
    s->kidnappings.push_back(kidnapping);
  }
}

// What can be judged only of the whole scenario: where the robot starts and
// is set down in the world, what the goto commands steer by, and that every
// sensor's period falls on physics steps.
void check_scenario(YamlMap& root, const Scenario& s) {
  const Map2D map = build_map(s.world);
  if (const std::string problem = placement_problem(map, s.robot, s.X_map_base_start); !problem.empty()) {
    root.fail("start", "(" + std::to_string(s.X_map_base_start.x_m) + ", " + std::to_string(s.X_map_base_start.y_m) +
                           ") " + problem);
  }
  for (const ScriptCommand& command : s.commands) {
    if (!command.go_to || command.go_to->estimator.empty()) continue;
    bool known = false;
    for (const auto& config : s.estimators) known = known || config.name == command.go_to->estimator;
    if (!known) {
      throw ConfigError(command.where, "goto.estimator '" + command.go_to->estimator + "' is not one of this scenario's estimators");
    }
  }
  // Set down inside a wall, Bullet would throw the robot out of it.
  std::optional<FreeSpace> free_space;  // built only when a kidnapping needs checking
  for (std::size_t i = 0; i < s.kidnappings.size(); ++i) {
    const Kidnapping& kidnapping = s.kidnappings[i];
    const std::string field = "kidnap[" + std::to_string(i) + "].to";
    try {
      if (!free_space) free_space.emplace(map, 0.05, kFootprintClearance_m);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(kidnapping.to_where, field + " cannot be checked: " + e.what());
    }
    if (!free_space->is_free({kidnapping.X_map_base_to.x_m, kidnapping.X_map_base_to.y_m})) {
      throw ConfigError(kidnapping.to_where, field + " must be a free place inside the world's walls");
    }
    if (const std::string problem = placement_problem(map, s.robot, kidnapping.X_map_base_to); !problem.empty()) {
      throw ConfigError(kidnapping.to_where, field + " " + problem);
    }
  }
  // The sonar fires on physics steps.
  if (root.has("sonar") && !is_whole_multiple(s.sonar.slot_s, s.physics.step_s)) {
    YamlMap(root.value("sonar"), root.file(), "sonar").fail("slot_s", "must be a whole multiple of physics.step_s");
  }
  // So does the laser.
  if (s.laser.enabled && !is_whole_multiple(1.0 / s.robot.laser->rate_hz, s.physics.step_s)) {
    root.fail("laser", "the URDF's laser.rate_hz (" + std::to_string(s.robot.laser->rate_hz) +
                           " Hz) must make its period a whole multiple of physics.step_s");
  }
  check_periods(root, s);
}

// Reads every block (each reader checks what its own keys say), then checks
// the whole (check_scenario).
Scenario read_scenario(YAML::Node yaml, const std::string& path, std::optional<std::uint64_t> seed_override) {
  YamlMap root(yaml, path, "");
  Scenario s;
  SetupReading reading;
  reading.seed_override = seed_override;
  static_cast<EstimationSetup&>(s) = read_estimation_setup(root, reading);
  // A week of simulated time: over an hour of computing at the runner's
  // real-time factors, streamed to the run folder as it goes.
  s.duration_s = root.required_number("duration_s", {0.0, 604800.0, true});
  if (root.has("surfaces")) read_surfaces(root.map("surfaces"), &s.world);
  if (root.has("physics")) read_physics(root.map("physics"), &s.physics);
  if (root.has("controller")) read_controller(root.map("controller"), &s.controller);
  if (root.has("encoders")) read_encoders(root.map("encoders"), &s);
  if (root.has("robot_errors")) read_robot_errors(root.map("robot_errors"), &s.robot_errors);
  read_commands(root, &s);
  if (root.has("expect_memory")) read_memory_expectation(root, &s);
  read_kidnappings(root, &s);
  read_snapshot_requests(root, s.duration_s, &s);
  root.finish();
  check_scenario(root, s);
  return s;
}

}  // namespace

Scenario load_scenario(const std::string& path_or_name, std::optional<std::uint64_t> seed_override,
                       const std::vector<ScenarioOverride>& overrides) {
  // A name that is no file here is a scenario driftlab or DRIFTLAB_PATH ships (shipped_data.h).
  const std::string path = argument_file(DataKind::kScenario, path_or_name);
  // The file is read once: what the run keeps is what it ran. Each read
  // parses the text afresh (a copy of a parsed document loses its positions)
  // and applies the first `count` overrides.
  // Each is applied to a fresh parse, and an error is traced to its override
  // by reading again with fewer: their number is bounded.
  constexpr std::size_t kMostOverrides = 1000;
  if (overrides.size() > kMostOverrides) {
    throw ConfigError({path + ", --set", 0, 0}, std::to_string(overrides.size()) + " overrides (--set and --grid); at most 1000");
  }
  const std::string text = read_config_text(path);
  const auto read_with = [&](std::size_t count) {
    YAML::Node yaml = parse_yaml_text(text, path);
    apply_overrides(yaml, {overrides.begin(), overrides.begin() + static_cast<std::ptrdiff_t>(count)}, path);
    Scenario scenario = read_scenario(yaml, path, seed_override);
    scenario.source_text = text;
    for (std::size_t i = 0; i < count; ++i) scenario.override_origins.emplace_back(overrides[i].key, overrides[i].origin());
    return scenario;
  };
  try {
    return read_with(overrides.size());
  } catch (const ConfigError& e) {
    if (overrides.empty()) throw;
    // The error belongs to the first override with which it appears (the
    // file alone may be fine, and the message may sit at a line of the file
    // that the override made wrong, e.g. a period that no longer divides).
    const auto same_error = [&](std::size_t count) {
      try {
        read_with(count);
      } catch (const ConfigError& other) {
        return std::string(other.what()) == e.what();
      }
      return false;
    };
    if (same_error(0)) throw;  // the file's own error
    std::size_t culprit = 1;
    while (culprit < overrides.size() && !same_error(culprit)) ++culprit;
    throw ConfigError({path + ", " + overrides[culprit - 1].origin(), 0, 0}, e.message());
  }
}

}  // namespace driftlab
