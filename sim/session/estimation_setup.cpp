// SPDX-License-Identifier: Apache-2.0
#include "sim/session/estimation_setup.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "estimators/free_space.h"
#include "estimators/parallel_blocks.h"
#include "estimators/trajectory_metrics.h"
#include "sim/config/model_parameters.h"
#include "sim/config/nearest_name.h"
#include "sim/external/child_process.h"
#include "sim/external/plugin_library.h"
#include "sim/model/world_map.h"
#include "sim/session/estimator_factory.h"

namespace driftlab {

namespace {

constexpr std::int64_t kMostSamples = 10'000'000;
constexpr std::int64_t kMostSweepSeeds = 100'000;

// `type: plugin` (library, estimator) or `type: process` (command,
// working_directory, timeout_s), each with `params:` for the estimator itself
// and `localizes:`. The plugin's library is loaded here, the program looked
// for; a plugin's params are checked once the setup is complete
// (check_plugin_params), a program's when it starts.
void read_external_estimator(YamlMap& map, const std::string& type, EstimatorConfig* config) {
  const std::string& source = map.file();
  if (type == "plugin") {
    config->type = EstimatorConfig::Type::kPlugin;
    config->plugin_library = std::filesystem::absolute(resolve_config_path(source, map.required_string("library"))).string();
    const PluginLibrary* library = nullptr;
    try {
      library = &load_plugin_library(config->plugin_library);
    } catch (const std::runtime_error& e) {
      map.fail("library", "'" + config->plugin_library + "' " + e.what());
    }
    config->plugin_type = map.required_string("estimator");
    if (!library->types.count(config->plugin_type)) {
      std::string known;
      for (const std::string& name : library->type_names()) known += (known.empty() ? "'" : ", '") + name + "'";
      map.fail("estimator", "'" + config->plugin_type + "' is not a type the library registers (it registers " + known + ")");
    }
  } else {
    config->type = EstimatorConfig::Type::kProcess;
    ProcessEstimatorSettings& p = config->process;
    const std::vector<YAML::Node> command = map.sequence("command");
    if (command.empty()) map.fail("command", "is required: the program and its arguments, e.g. [python3, my_filter.py]");
    if (command.size() > 256) map.fail("command", "may hold at most 256 words");
    for (const YAML::Node& word : command) {
      if (!word.IsScalar() || word.Scalar().empty()) map.fail("command", "must be a list of non-empty strings");
      p.command.push_back(word.Scalar());
    }
    // The program runs in the config's folder (or one relative to it), so its relative paths are the config's.
    const std::string folder = resolve_config_path(source, map.string("working_directory", "."));
    p.working_directory = std::filesystem::absolute(folder).lexically_normal().string();
    std::error_code error;
    if (!std::filesystem::is_directory(p.working_directory, error)) {
      map.fail("working_directory", "'" + p.working_directory + "' is not a folder");
    }
    if (const std::string problem = program_problem(p.command[0], p.working_directory); !problem.empty()) {
      map.fail("command", "'" + p.command[0] + "' " + problem);
    }
    p.timeout_s = map.number("timeout_s", p.timeout_s, {1e-3, 3600.0, false});
  }
  config->localizes = map.boolean("localizes", false);
  config->params_file = source;
  config->params_field = map.field("params");
  if (map.has("params")) config->params = map.map("params").node();
}

EstimatorConfig read_estimator(const std::string& name, YamlMap& parent, const SonarSettings& sonar) {
  // The name becomes a file name (<name>.tum) and a CSV column prefix.
  bool safe = !name.empty() && name != "truth" && name != kGoalsExpectationKey;
  for (const char c : name) safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!safe) parent.fail(name, "is not a usable estimator name (letters, digits and '_' only; not 'truth' or 'goals')");
  YamlMap map = parent.map(name);
  EstimatorConfig config;
  config.name = name;
  config.where = position_of(map.node(), map.file());
  const std::string type = map.string("type", name);
  if (type == "dead_reckoning") {
    config.type = EstimatorConfig::Type::kDeadReckoning;
  } else if (type == "gaussian") {
    config.type = EstimatorConfig::Type::kGaussian;
  } else if (type == "samples") {
    config.type = EstimatorConfig::Type::kSamples;
  } else if (type == "mcl") {
    config.type = EstimatorConfig::Type::kMcl;
    config.localizes = true;
  } else if (type == "plugin" || type == "process") {
    read_external_estimator(map, type, &config);
    map.finish();
    return config;
  } else {
    map.fail("type", "must be 'dead_reckoning', 'gaussian', 'samples', 'mcl', 'plugin' or 'process', got '" + type + "'");
  }
  if (map.has("correction")) {
    YamlMap correction = map.map("correction");
    read_odometry_correction(correction, &config.correction);
    correction.finish();
  }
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
    YamlMap error_model = map.map("error_model");
    config.error_model = read_odometry_error_model(error_model);
    error_model.finish();
  }
  if (config.type == EstimatorConfig::Type::kSamples || config.type == EstimatorConfig::Type::kMcl) {
    SampledPoseSettings& samples = config.samples;
    // 32 bytes a sample at rest, 56 from a filter's first resampling on, 80 at most: about 0.8 GB.
    samples.count = static_cast<std::size_t>(
        map.integer("count", static_cast<std::int64_t>(samples.count), 2, kMostSamples));
    const std::string estimate = map.string("estimate", "mean");
    if (estimate == "heaviest_cluster") {
      samples.estimate = SampledPoseSettings::Estimate::kHeaviestCluster;
    } else if (estimate != "mean") {
      map.fail("estimate", "must be 'mean' or 'heaviest_cluster', got '" + estimate + "'");
    }
    if (map.has("cluster_bins")) {
      YamlMap bins = map.map("cluster_bins");
      samples.cluster_bins.cell_m = bins.number("cell_m", samples.cluster_bins.cell_m, {1e-3, 1e3, false});
      samples.cluster_bins.heading_rad = bins.number("heading_rad", samples.cluster_bins.heading_rad, {1e-3, 2.0 * M_PI, false});
      bins.finish();
    }
    samples.update_distance_m = map.number("update_distance_m", samples.update_distance_m, kNonNegative);
    samples.update_angle_rad = map.number("update_angle_rad", samples.update_angle_rad, kNonNegative);
    const std::string sampler = map.string("normal_sampler", "polar");
    if (sampler == "table") {
      samples.normal_sampler = NormalSamplerKind::kTable;
    } else if (sampler != "polar") {
      map.fail("normal_sampler", "must be 'polar' or 'table', got '" + sampler + "'");
    }
  }
  if (config.type == EstimatorConfig::Type::kMcl) {
    // The filter's sonar model: the simulated sonar's, with a uniform share,
    // unless the scenario says otherwise (set wrong on purpose, say).
    MclSettings& m = config.mcl;
    m.sonar_model = sonar.model;
    m.sonar_model.uniform_weight = SonarModelParameters{}.uniform_weight;
    m.cone_half_angle_rad = sonar.cone_half_angle_rad;
    m.rays_per_cone = sonar.rays_per_cone;
    if (map.has("sonar_model")) {
      YamlMap sm = map.map("sonar_model");
      SonarModelParameters& p = m.sonar_model;
      read_sonar_echo(sm, &p);
      p.uniform_weight = sm.number("uniform_weight", p.uniform_weight, {0.0, 1.0, false});
      sm.finish();
    }
    const std::string sensor = map.string("sensor", "sonar");
    if (sensor == "laser") {
      m.sensor = MclSettings::Sensor::kLaser;
    } else if (sensor != "sonar") {
      map.fail("sensor", "must be sonar or laser, got '" + sensor + "'");
    }
    if (map.has("laser_model")) {
      if (m.sensor != MclSettings::Sensor::kLaser) map.fail("laser_model", "needs sensor: laser");
      YamlMap lm = map.map("laser_model");
      LaserModelSettings& l = m.laser;
      const std::string type = lm.string("type", "likelihood_field");
      if (type == "beam") {
        l.model = LaserModelSettings::Model::kBeam;
      } else if (type != "likelihood_field") {
        lm.fail("type", "must be likelihood_field or beam, got '" + type + "'");
      }
      l.max_beams = static_cast<int>(lm.integer("max_beams", l.max_beams, 1, LaserMount::kMostBeams));
      const NumberRule share{0.0, 1.0, false};
      l.beam.z_hit = lm.number("z_hit", l.beam.z_hit, share);
      l.beam.z_short = lm.number("z_short", l.beam.z_short, share);
      l.beam.z_max = lm.number("z_max", l.beam.z_max, share);
      l.beam.z_rand = lm.number("z_rand", l.beam.z_rand, share);
      l.beam.sigma_hit_m = lm.number("sigma_hit_m", l.beam.sigma_hit_m, {0.0, 100.0, true});
      l.beam.lambda_short_per_m = lm.number("lambda_short_per_m", l.beam.lambda_short_per_m, {0.0, 1000.0, true});
      l.field.max_distance_m = lm.number("max_distance_m", l.field.max_distance_m, {0.0, 100.0, true});
      l.field.cell_m = lm.number("cell_m", l.field.cell_m, {0.005, 10.0, false});
      LaserBeamModelParameters checked = l.beam;
      checked.range_max_m = 100.0;  // the laser's own is checked against σ when the filter is built
      if (const std::string problem = checked.validate(); !problem.empty()) lm.fail("z_hit", problem);
      lm.finish();
    }
    m.resample_ess_fraction = map.number("resample_ess_fraction", m.resample_ess_fraction, {0.0, 1.0, false});
    m.roughening = map.number("roughening", m.roughening, kNonNegative);
    m.global = map.boolean("global", m.global);
    m.clearance_m = map.number("clearance_m", m.clearance_m, kNonNegative);
    m.threads = static_cast<int>(map.integer("threads", m.threads, 0, ParallelBlocks::kMostThreads));
    // KLD-adaptive counts: min_count and max_count in place of count.
    if (map.has("min_count") || map.has("max_count") || map.has("kld")) {
      if (map.has("count")) map.fail("count", "cannot be given with min_count and max_count (KLD-adaptive counts)");
      MclSettings::Kld& kld = m.kld;
      kld.enabled = true;
      kld.min_count = static_cast<std::size_t>(map.integer("min_count", static_cast<std::int64_t>(kld.min_count), 2, kMostSamples));
      kld.max_count = static_cast<std::size_t>(map.integer("max_count", static_cast<std::int64_t>(kld.max_count), 2, kMostSamples));
      if (kld.max_count < kld.min_count) map.fail("max_count", "must be at least min_count (" + std::to_string(kld.min_count) + ")");
      if (map.has("kld")) {
        YamlMap k = map.map("kld");
        kld.epsilon = k.number("epsilon", kld.epsilon, {1e-6, 1.0, false});
        kld.delta = k.number("delta", kld.delta, {1e-9, 0.5, false});
        kld.bins.cell_m = k.number("cell_m", kld.bins.cell_m, {1e-3, 1e3, false});
        kld.bins.heading_rad = k.number("heading_rad", kld.bins.heading_rad, {1e-3, 2.0 * M_PI, false});
        k.finish();
      }
      config.samples.count = kld.max_count;  // the set starts at its most
    }
    if (map.has("recovery")) {
      YamlMap recovery = map.map("recovery");
      const std::string method = recovery.string("method", "consistency_test");
      if (method == "consistency_test") {
        if (m.sensor == MclSettings::Sensor::kLaser) {
          recovery.fail("method", "consistency_test weighs sonar readings against the sonar model's moments; on the laser, use augmented_mcl");
        }
        m.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
        ConsistencyMonitorSettings& t = m.recovery_test;
        t.window_readings = recovery.number("window_readings", t.window_readings, {2.0, 1e6, false});
        t.z = recovery.number("z", t.z, {0.0, 40.0, true});
        t.slow_window_readings = recovery.number("slow_window_readings", t.slow_window_readings, {2.0, 1e6, false});
        t.slow_z = recovery.number("slow_z", t.slow_z, {0.0, 40.0, true});
        t.false_alarms_per_hour = recovery.number("false_alarms_per_hour", t.false_alarms_per_hour, {0.0, 1e6, true});
        // The ring's rate: one reading a slot, unless the scenario says otherwise (a replayed log's own rate).
        t.readings_per_second = recovery.number("readings_per_second", 1.0 / sonar.slot_s, {0.0, 1e6, true});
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

// The filter's grids fit over the map, and a global start has somewhere to
// spread its samples (else it would start at the known pose, unannounced).
// The free space is laid out here for maps of up to 10^6 cells (a few
// milliseconds); a larger map's is checked when the filter is built, before
// the run starts (estimator_factory.cpp).
void check_mcl_map(const WorldDescription& world, const MclSettings& settings, YamlMap entry) {
  constexpr double kCheckedAtLoad = 1e6;
  const Map2D map = build_map(world);
  const double cells = FreeSpace::cells_over(map, settings.map_cell_m);
  if (cells > static_cast<double>(FreeSpace::kMostCells)) {
    char what[160];
    std::snprintf(what, sizeof what, "mcl: its grids over the world would hold %.3g cells of %g m; at most %.0e",
                  cells, settings.map_cell_m, static_cast<double>(FreeSpace::kMostCells));
    entry.fail("type", what);
  }
  if (settings.global && cells <= kCheckedAtLoad &&
      FreeSpace(map, settings.map_cell_m, settings.clearance_m).free_cell_count() == 0) {
    entry.fail("global", "needs free space to spread the samples over: no place of the map is enclosed by walls and " +
                             std::to_string(settings.clearance_m) + " m (clearance_m) from every wall and box");
  }
}

void read_sonar(YamlMap sonar, SonarSettings* so) {
  so->enabled = sonar.boolean("enabled", true);
  // slot_s must be a whole number of physics steps: a scenario checks it.
  so->slot_s = sonar.number("slot_s", so->slot_s, kPositive);
  so->cone_half_angle_rad = sonar.number("cone_half_angle_rad", so->cone_half_angle_rad, {0.0, M_PI / 2.0, false});
  // The filter's cone table holds at most 127 rays a cone; the simulated sonar casts as many.
  so->rays_per_cone = static_cast<int>(sonar.integer("rays_per_cone", so->rays_per_cone, 1, 127));
  SonarModelParameters& m = so->model;
  m.max_range_m = sonar.number("max_range_m", m.max_range_m, kPositive);
  m.min_range_m = sonar.number("min_range_m", m.min_range_m, {0.0, m.max_range_m, false});
  if (!(m.min_range_m < m.max_range_m)) sonar.fail("min_range_m", "must be below max_range_m");
  read_sonar_echo(sonar, &m);
  m.reflection_limit_rad = sonar.number("reflection_limit_rad", m.reflection_limit_rad, {0.0, M_PI / 2.0, true});
  sonar.finish();
}

void read_laser(YamlMap laser, const RobotDescription& robot, LaserSettings* settings) {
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
  bounds.finish();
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
        if (config->type == EstimatorConfig::Type::kDeadReckoning) {
          claims.fail(quantity, "needs an estimator with a covariance (dead reckoning has none)");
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

}  // namespace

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

std::string resolve_config_path(const std::string& config_path, const std::string& relative) {
  const std::filesystem::path base = std::filesystem::path(config_path).parent_path();
  return (base / relative).lexically_normal().string();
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
  const std::string robot_file = resolve_config_path(path, root.required_string("robot"));
  if (!reading.replay || root.has("world")) s.world = load_world(resolve_config_path(path, root.required_string("world")));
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
    read_sonar(root.map("sonar"), &s.sonar);
    if (s.robot.sonars.empty()) root.fail("sonar", "needs a robot whose URDF names sonar transducers");
  }
  if (root.has("laser")) {
    if (!s.robot.laser) root.fail("laser", "needs a robot whose URDF has a <laser> in its <driftlab> element");
    read_laser(root.map("laser"), s.robot, &s.laser);
  }
  YamlMap estimators = root.map("estimators");
  for (const std::string& name : estimators.keys()) s.estimators.push_back(read_estimator(name, estimators, s.sonar));
  if (s.estimators.empty()) root.fail("estimators", "must name at least one estimator");
  for (const auto& config : s.estimators) {
    if (config.type == EstimatorConfig::Type::kMcl && config.mcl.sensor == MclSettings::Sensor::kSonar && !s.sonar.enabled) {
      root.fail("estimators", config.name + ": an mcl estimator needs the robot's sonars (a `sonar:` block)");
    }
    if (config.type == EstimatorConfig::Type::kMcl && config.mcl.sensor == MclSettings::Sensor::kLaser && !s.laser.enabled) {
      root.fail("estimators", config.name + ": an mcl estimator on the laser needs the robot's laser (a `laser:` block)");
    }
    if (config.type == EstimatorConfig::Type::kMcl && reading.replay && !root.has("world")) {
      root.fail("estimators", config.name + ": an mcl estimator needs a `world:`, the map it localizes in");
    }
    if (config.type == EstimatorConfig::Type::kMcl) check_mcl_map(s.world, config.mcl, estimators.map(config.name));
  }
  if (root.has("expect")) read_expectations(root.map("expect"), &s);
  if (root.has("expect_sweep")) read_sweep_expectations(root.map("expect_sweep"), &s);
  check_plugin_params(s);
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
    const std::string view = options.string("view", "map");
    if (view == "map") {
      o.view = SnapshotView::kMap;
    } else if (view == "robot") {
      o.view = SnapshotView::kRobot;
    } else {
      options.fail("view", "must be 'map' or 'robot', got '" + view + "'");
    }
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
