// SPDX-License-Identifier: Apache-2.0
#include "sim/session/estimation_setup.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "estimators/sonar_model.h"
#include "estimators/trajectory_metrics.h"
#include "sim/config/model_parameters.h"
#include "sim/config/nearest_name.h"
#include "sim/config/shipped_data.h"
#include "sim/estimator_types/estimator_types.h"
#include "sim/model/world_map.h"
#include "sim/session/estimator_factory.h"

namespace driftlab {

namespace {

// A world or robot key's file: a path relative to the config, or a name
// (`world: office`) looked up as shipped_data.h says.
std::string data_file(YamlMap& root, const char* key, DataKind kind) {
  const std::string value = root.required_string(key);
  if (!is_data_name(value)) return resolve_config_path(root.file(), value);
  const std::string folder = std::filesystem::path(root.file()).parent_path().string();
  const std::string file = find_data_file(kind, value, folder);
  if (file.empty()) root.fail(key, "'" + value + "' " + data_not_found(kind, value, folder));
  return file;
}

constexpr std::int64_t kMostSweepSeeds = 100'000;

// The entry's name, its type, and `localizes:` where the type leaves it to
// the entry; the type's reader reads the rest.
EstimatorConfig read_estimator(const std::string& name, YamlMap& parent, const EstimatorReading& reading) {
  // The name becomes a file name (<name>.tum) and a CSV column prefix.
  bool safe = !name.empty() && name != "truth" && name != kGoalsExpectationKey;
  for (const char c : name) safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!safe) parent.fail(name, "is not a usable estimator name (letters, digits and '_' only; not 'truth' or 'goals')");
  YamlMap map = parent.map(name);
  EstimatorConfig config;
  config.name = name;
  config.where = position_of(map.node(), map.file());
  const std::string type = map.string("type", name);
  config.type = find_estimator_type(type);
  if (!config.type) {
    std::vector<std::string> names;
    for (const EstimatorType* known : estimator_types()) names.push_back(known->name);
    map.fail("type", "must be " + one_of_text(names) + ", got '" + type + "'");
  }
  config.type->read(map, reading, &config);
  config.localizes = config.type->localizes == EstimatorType::Localizes::kAlways ||
                     (config.type->localizes == EstimatorType::Localizes::kWhenSaid && map.boolean("localizes", false));
  map.finish();
  return config;
}

// Each type's checks against the whole setup, with the context its estimator will be made with.
void check_estimators(YamlMap& root, const SetupReading& reading, const EstimationSetup& s) {
  const bool has_world = !reading.replay || root.has("world");
  std::shared_ptr<const Map2D> map;  // built once, for the checks that make an estimator
  YamlMap estimators = root.map("estimators");
  for (const EstimatorConfig& config : s.estimators) {
    if (!config.type->check) continue;
    const EstimatorSetupFacts facts{root, has_world ? &s.world : nullptr, s.sonar.enabled, s.laser.enabled, [&] {
                                      if (!map && has_world) map = std::make_shared<const Map2D>(build_map(s.world));
                                      return estimator_context(s, config.name, map);
                                    }};
    config.type->check(config, facts, estimators.map(config.name));
  }
}

// Marks the caller's keys of a sensor's block read: they are its, not the model's.
void skip_source_keys(YamlMap& block, const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    if (block.has(key)) block.value(key);
  }
}

void read_sonar(YamlMap sonar, const SetupReading& reading, SonarSettings* so) {
  skip_source_keys(sonar, reading.sonar_source_keys);
  so->enabled = sonar.boolean("enabled", true);
  // slot_s must be a whole number of physics steps: a scenario checks it.
  so->slot_s = sonar.number("slot_s", so->slot_s, kPositive);
  so->cone_half_angle_rad = sonar.number("cone_half_angle_rad", so->cone_half_angle_rad, {0.0, M_PI / 2.0, false});
  // The filter's cone table holds at most 127 rays a cone; the simulated sonar casts as many.
  so->rays_per_cone = static_cast<int>(sonar.integer("rays_per_cone", so->rays_per_cone, 1, 127));
  SonarModelParameters& m = so->model;
  // A Polaroid transducer hears to about 10 m; the filter's cone table and
  // likelihood row grow with the range.
  m.max_range_m = sonar.number("max_range_m", m.max_range_m, {0.0, 100.0, true});
  m.min_range_m = sonar.number("min_range_m", m.min_range_m, {0.0, m.max_range_m, false});
  if (!(m.min_range_m < m.max_range_m)) sonar.fail("min_range_m", "must be below max_range_m");
  read_sonar_echo(sonar, &m);
  m.reflection_limit_rad = sonar.number("reflection_limit_rad", m.reflection_limit_rad, {0.0, M_PI / 2.0, true});
  sonar.finish();
}

void read_laser(YamlMap laser, const SetupReading& reading, const RobotDescription& robot, LaserSettings* settings) {
  skip_source_keys(laser, reading.laser_source_keys);
  settings->enabled = laser.boolean("enabled", true);
  LaserBeamModelParameters& m = settings->model;
  m.range_max_m = robot.laser->range_max_m;
  const NumberRule share{0.0, 1.0, false};
  m.z_hit = laser.number("z_hit", m.z_hit, share);
  m.z_short = laser.number("z_short", m.z_short, share);
  m.z_max = laser.number("z_max", m.z_max, share);
  m.z_rand = laser.number("z_rand", m.z_rand, share);
  m.sigma_hit_m = laser.number("sigma_hit_m", m.sigma_hit_m, {0.0, m.range_max_m, true});
  m.lambda_short_per_m = laser.number("lambda_short_per_m", m.lambda_short_per_m, {0.0, 1000.0, true});
  if (const std::string problem = m.validate(); !problem.empty()) laser.fail("z_hit", problem);
  laser.finish();
}

void read_expectations(YamlMap expect, EstimationSetup* s) {
  for (const std::string& estimator : expect.keys()) {
    // `goals` is the reserved key for the goto commands' goal errors.
    const bool goals = estimator == kGoalsExpectationKey;
    bool known = goals;
    for (const auto& config : s->estimators) known = known || config.name == estimator;
    if (!known) {
      std::vector<std::string> names{kGoalsExpectationKey};
      for (const auto& config : s->estimators) names.push_back(config.name);
      const std::string near = nearest_name(estimator, names);
      expect.fail(estimator, "is not one of this scenario's estimators (nor 'goals')" +
                                 (near.empty() ? std::string() : "; did you mean " + near + "?"));
    }
    YamlMap metrics = expect.map(estimator);
    for (const std::string& metric : metrics.keys()) {
      const std::vector<std::string> names = goals ? goal_metric_names() : TrajectoryMetrics::names();
      if (std::find(names.begin(), names.end(), metric) == names.end()) {
        const std::string near = nearest_name(metric, names);
        metrics.fail(metric, "is not a metric (" + (near.empty() ? std::string() : "did you mean " + near + "? ") +
                                 "docs/reference.md lists them)");
      }
      YamlMap bounds = metrics.map(metric);
      Expectation expectation;
      expectation.estimator = estimator;
      expectation.metric = metric;
      expectation.where = position_of(bounds.node(), s->source_file);
      read_min_max(bounds, kAnyNumber, "an expectation", &expectation.min, &expectation.max);
      bounds.finish();
      s->expectations.push_back(expectation);
    }
  }
}

void read_sweep_bounds(YamlMap bounds, SweepExpectation* e, const NumberRule& rule) {
  read_min_max(bounds, rule, "a bound", &e->min, &e->max);
  e->prove = bounds.boolean("prove", false);
  bounds.finish();
}

// A margin's amount: a number in the metric's unit, or a percentage of the
// baseline's mean ("10%").
void read_margin_amount(YamlMap& margin, const std::string& key, CompareMargin* m) {
  const YAML::Node value = margin.value(key);
  if (value.IsScalar() && !value.Scalar().empty() && value.Scalar().back() == '%') {
    const std::string digits = value.Scalar().substr(0, value.Scalar().size() - 1);
    char* end = nullptr;
    const double percent = std::strtod(digits.c_str(), &end);
    if (digits.empty() || *end != '\0' || !(percent >= 0.0 && percent <= 1000.0)) {
      margin.fail(key, "must be a number in the metric's unit or a percentage from 0% to 1000%, got '" + value.Scalar() + "'");
    }
    m->amount = percent / 100.0;
    m->relative = true;
    return;
  }
  m->amount = margin.required_number(key, {0.0, 1e12, false});
}

}  // namespace

std::string CompareMargin::name() const {
  char amount_text[32];
  std::snprintf(amount_text, sizeof amount_text, relative ? "%.6g%%" : "%.6g", relative ? 100.0 * amount : amount);
  return estimator + "." + metric + (rise ? " rises" : " drops") + " at most " + std::string(amount_text) + (prove ? " (to be shown)" : "");
}

void read_compare_margins(YamlMap block, EstimationSetup* s) {
  for (const std::string& key : block.keys()) {
    bool known_estimator = false;
    for (const auto& c : s->estimators) known_estimator = known_estimator || c.name == key;
    if (!known_estimator) block.fail(key, "is not one of this scenario's estimators");
    YamlMap metrics = block.map(key);
    for (const std::string& metric : metrics.keys()) {
      bool known = metric == "success_rate";  // a run's success (1 or 0): its mean the success rate
      for (const auto& name : TrajectoryMetrics::names()) known = known || name == metric;
      if (!known) metrics.fail(metric, "is not success_rate or a metric (docs/reference.md lists them)");
      YamlMap margin = metrics.map(metric);
      CompareMargin m;
      m.estimator = key;
      m.metric = metric;
      m.where = position_of(metrics.value(metric), s->source_file);
      const bool higher_is_better = metric == "converged" || metric == "in_95_ellipse_fraction" || metric == "success_rate";
      const int given = margin.has("rise_at_most") + margin.has("drop_at_most") + margin.has("worse_by_at_most");
      if (given != 1) margin.fail("rise_at_most", "exactly one of rise_at_most, drop_at_most or worse_by_at_most is required");
      if (margin.has("worse_by_at_most")) {
        if (metric == "nees_mean" || metric == "nees_final") {
          margin.fail("worse_by_at_most", "a NEES is worse either way (over- or underconfident): say rise_at_most or drop_at_most");
        }
        m.rise = !higher_is_better;
        read_margin_amount(margin, "worse_by_at_most", &m);
      } else {
        m.rise = margin.has("rise_at_most");
        read_margin_amount(margin, m.rise ? "rise_at_most" : "drop_at_most", &m);
      }
      m.prove = margin.boolean("prove", false);
      margin.finish();
      s->compare_margins.push_back(m);
    }
    metrics.finish();
  }
  block.finish();
}

void read_sweep_expectations(YamlMap block, EstimationSetup* s) {
  for (const std::string& key : block.keys()) {
    if (key == "seeds") {
      s->sweep_seed_count = static_cast<std::uint64_t>(block.integer("seeds", 0, 2, kMostSweepSeeds));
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
        read_sweep_bounds(claims.map(quantity), &e, rate);
      } else if (quantity == "converged_rate") {
        if (!config->localizes) claims.fail(quantity, "applies to localizing estimators only (mcl, or `localizes: true`)");
        e.kind = SweepExpectation::Kind::kConvergedRate;
        read_sweep_bounds(claims.map(quantity), &e, rate);
      } else if (quantity == "nees_consistent") {
        if (!config->type->has_covariance) {
          claims.fail(quantity, "needs an estimator with a covariance (" + config->type->name + " has none)");
        }
        e.kind = SweepExpectation::Kind::kNeesConsistent;
        if (!claims.boolean(quantity, true)) claims.fail(quantity, "can only be claimed true (leave it out otherwise)");
      } else {
        bool known = false;
        for (const auto& name : TrajectoryMetrics::names()) known = known || name == quantity;
        if (!known) {
          claims.fail(quantity, "is not success_rate, converged_rate, nees_consistent or a metric (docs/reference.md lists them)");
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
          read_sweep_bounds(statistics.map(statistic), &m, kAnyNumber);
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

const std::vector<std::string>& goal_metric_names() {
  static const std::vector<std::string> kNames = {"max_position_error_m", "max_heading_error_rad"};
  return kNames;
}

std::string SweepExpectation::name() const {
  switch (kind) {
    case Kind::kSuccessRate: return estimator + ".success_rate";
    case Kind::kConvergedRate: return estimator + ".converged_rate";
    case Kind::kNeesConsistent: return estimator + ".nees_consistent";
    case Kind::kMetric: return estimator + "." + metric + "." + statistic;
  }
  return estimator;
}

DiffDriveGeometry EstimationSetup::odometry_geometry() const {
  DiffDriveGeometry geometry = robot.nominal_geometry();
  geometry.left_wheel_scale = odometry_left_wheel_scale;
  geometry.right_wheel_scale = odometry_right_wheel_scale;
  geometry.wheel_separation_m *= odometry_wheel_separation_scale;
  return geometry;
}

EstimationSetup read_estimation_setup(YamlMap& root, const SetupReading& reading) {
  EstimationSetup s;
  const std::string& path = root.file();
  s.source_file = path;
  s.name = root.string("name", std::filesystem::path(path).stem().string());
  // The name becomes part of the default run folder's path.
  bool safe_name = s.name[0] != '.';
  for (const char c : s.name) safe_name = safe_name && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!safe_name) root.fail("name", "must use letters, digits, '_', '-' and '.' only, and not start with '.'");
  s.description = root.string("description", "");

  // World and robot first: later keys refer to them.
  const std::string robot_file = data_file(root, "robot", DataKind::kRobot);
  if (!reading.replay || root.has("world")) s.world = load_world(data_file(root, "world", DataKind::kWorld));
  s.robot = load_robot(robot_file);

  s.seed = static_cast<std::uint64_t>(
      root.integer("seed", static_cast<std::int64_t>(s.seed), 0, std::numeric_limits<std::int64_t>::max()));
  if (reading.seed_override) s.seed = *reading.seed_override;

  if (root.has("start")) {
    YamlMap start = root.map("start");
    s.X_map_base_start = {start.number("x", 0.0), start.number("y", 0.0), wrap_angle(start.number("theta", 0.0))};
    if (start.has("sigma")) {
      YamlMap sigma = start.map("sigma");
      const NumberRule rule{0.0, 1e4, false};
      const double x = sigma.number("x_m", 0.0, rule), y = sigma.number("y_m", 0.0, rule);
      const double theta = sigma.number("theta_rad", 0.0, {0.0, M_PI, false});
      sigma.finish();
      if (x == 0.0 || y == 0.0 || theta == 0.0) start.fail("sigma", "needs x_m, y_m and theta_rad all above 0 (leave sigma out for a start known exactly)");
      s.start_covariance = Eigen::Vector3d(x * x, y * y, theta * theta).asDiagonal();
    }
    start.finish();
  }
  if (root.has("odometry_calibration")) {
    YamlMap calibration = root.map("odometry_calibration");
    const NumberRule scale{0.5, 1.5, false};
    s.odometry_left_wheel_scale = calibration.number("left_wheel_scale", s.odometry_left_wheel_scale, scale);
    s.odometry_right_wheel_scale = calibration.number("right_wheel_scale", s.odometry_right_wheel_scale, scale);
    s.odometry_wheel_separation_scale =
        calibration.number("wheel_separation_scale", s.odometry_wheel_separation_scale, scale);
    calibration.finish();
  }
  if (root.has("record")) {
    YamlMap record = root.map("record");
    // From 10 kHz (a replay's grid of records is counted in whole periods) to a day.
    s.record_period_s = record.number("period_s", s.record_period_s, {1e-4, 86400.0, false});
    record.finish();
  }
  if (root.has("sonar")) {
    read_sonar(root.map("sonar"), reading, &s.sonar);
    if (s.robot.sonars.empty()) root.fail("sonar", "needs a robot whose URDF names sonar transducers");
  }
  if (root.has("laser")) {
    if (!s.robot.laser) root.fail("laser", "needs a robot whose URDF has a <laser> in its <driftlab> element");
    read_laser(root.map("laser"), reading, s.robot, &s.laser);
  }
  YamlMap estimators = root.map("estimators");
  const EstimatorReading estimator_reading{s.sonar};
  for (const std::string& name : estimators.keys()) s.estimators.push_back(read_estimator(name, estimators, estimator_reading));
  if (s.estimators.empty()) root.fail("estimators", "must name at least one estimator");
  if (root.has("expect")) read_expectations(root.map("expect"), &s);
  if (root.has("expect_sweep")) read_sweep_expectations(root.map("expect_sweep"), &s);
  if (root.has("expect_compare")) read_compare_margins(root.map("expect_compare"), &s);
  check_estimators(root, reading, s);
  return s;
}

void read_snapshot_requests(YamlMap& root, double duration_s, EstimationSetup* s) {
  // Every frame stays in memory (as PNG) until the run folder is written, and
  // each is rendered at its full size: the frames of all requests together,
  // and their pixels, are bounded.
  constexpr double kMostFrames = 1000.0;
  constexpr double kMostPixels = 1000.0 * 1024.0 * 1024.0;
  const auto snapshots = root.sequence("snapshots");
  if (snapshots.size() > kMostFrames) root.fail("snapshots", "holds " + std::to_string(snapshots.size()) + " entries; at most 1000 snapshots a run");
  double frames = 0.0;
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    YamlMap entry(snapshots[i], s->source_file, "snapshots[" + std::to_string(i) + "]");
    SnapshotRequest request;
    if (entry.has("at") == entry.has("every")) entry.fail("at", "exactly one of 'at' (a time in s, or 'end') or 'every' is required");
    if (entry.has("every")) {
      request.kind = SnapshotRequest::Kind::kEvery;
      request.time_s = entry.required_number("every", kPositive);
      const double these = frames_taken(request, duration_s);
      if (frames + these > kMostFrames) {
        entry.fail("every", "would take " + std::to_string(static_cast<long long>(std::min(these + frames, 1e15))) +
                                " snapshots with the entries before it; at most 1000 a run");
      }
      frames += these;
    } else if (entry.value("at").IsScalar() && entry.value("at").Scalar() == "end") {
      request.kind = SnapshotRequest::Kind::kEnd;
    } else {
      request.kind = SnapshotRequest::Kind::kAt;
      request.time_s = entry.required_number("at", {0.0, duration_s, false});
    }
    if (request.kind != SnapshotRequest::Kind::kEvery) frames += 1.0;
    entry.finish();
    s->snapshots.push_back(request);
  }
  if (root.has("snapshot")) {
    YamlMap options = root.map("snapshot");
    SnapshotOptions& o = s->snapshot_options;
    o.width_px = static_cast<int>(options.integer("width", o.width_px, 16, 8192));
    o.height_px = static_cast<int>(options.integer("height", o.height_px, 16, 8192));
    o.view = choice(options, "view", SnapshotView::kMap, {{"map", SnapshotView::kMap}, {"robot", SnapshotView::kRobot}});
    o.robot_view_span_m = options.number("robot_view_span_m", o.robot_view_span_m, kPositive);
    const double pixels = frames * o.width_px * o.height_px;
    if (pixels > kMostPixels) {
      options.fail("width", "with " + std::to_string(static_cast<long long>(frames)) + " snapshots of " +
                                std::to_string(o.width_px) + "x" + std::to_string(o.height_px) + " would render " +
                                std::to_string(static_cast<long long>(pixels / 1e6)) +
                                " Mpx; at most 1049 Mpx a run (1000 frames of 1024x1024)");
    }
    options.finish();
  }
}

}  // namespace driftlab
