// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/mcl_type.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estimators/free_space.h"
#include "estimators/laser_scan.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/parallel_blocks.h"
#include "sim/config/available_cores.h"
#include "sim/config/model_parameters.h"
#include "sim/estimator_types/samples_type.h"
#include "sim/model/robot_description.h"
#include "sim/model/world_map.h"

namespace driftlab {

namespace {

constexpr double kFreeSpaceBytesPerCell = 17.0;  // estimators/free_space.h
constexpr double kConeEntryBytes = 4.0;          // estimators/sonar_cone_table.h, per cell and heading

// The filter's sonar model: the simulated sonar's, with a uniform share,
// unless the entry says otherwise (set wrong on purpose, say).
void read_sonar_belief(YamlMap& entry, const SonarSettings& sonar, MclSettings* m) {
  m->sonar_model = sonar.model;
  m->sonar_model.uniform_weight = SonarModelParameters{}.uniform_weight;
  m->cone_half_angle_rad = sonar.cone_half_angle_rad;
  m->rays_per_cone = sonar.rays_per_cone;
  if (entry.has("sonar_model")) {
    YamlMap sm = entry.map("sonar_model");
    SonarModelParameters& p = m->sonar_model;
    read_sonar_echo(sm, &p);
    p.uniform_weight = sm.number("uniform_weight", p.uniform_weight, {0.0, 1.0, false});
    sm.finish();
  }
}

// The beam model's mixture and σ, λ (the laser model's, or the ranges the consistency test assumes).
void read_laser_beam_parameters(YamlMap& lm, LaserBeamModelParameters* beam) {
  const NumberRule share{0.0, 1.0, false};
  beam->z_hit = lm.number("z_hit", beam->z_hit, share);
  beam->z_short = lm.number("z_short", beam->z_short, share);
  beam->z_max = lm.number("z_max", beam->z_max, share);
  beam->z_rand = lm.number("z_rand", beam->z_rand, share);
  beam->sigma_hit_m = lm.number("sigma_hit_m", beam->sigma_hit_m, {0.0, 100.0, true});
  beam->lambda_short_per_m = lm.number("lambda_short_per_m", beam->lambda_short_per_m, {0.0, 1000.0, true});
  LaserBeamModelParameters checked = *beam;
  checked.range_max_m = 100.0;  // the laser's own is checked against σ when the filter is built
  if (const std::string problem = checked.validate(); !problem.empty()) lm.fail("z_hit", problem);
}

void read_laser_model(YamlMap lm, LaserModelSettings* l) {
  l->model = choice(lm, "type", l->model,
                    {{"likelihood_field", LaserModelSettings::Model::kLikelihoodField},
                     {"beam", LaserModelSettings::Model::kBeam}});
  l->max_beams = static_cast<int>(lm.integer("max_beams", l->max_beams, 1, LaserMount::kMostBeams));
  read_laser_beam_parameters(lm, &l->beam);
  l->field.max_distance_m = lm.number("max_distance_m", l->field.max_distance_m, {0.0, 100.0, true});
  l->field.cell_m = lm.number("cell_m", l->field.cell_m, {0.005, 10.0, false});
  lm.finish();
}

// KLD-adaptive counts: min_count and max_count in place of count.
void read_kld(YamlMap& entry, MclTypeSettings* s) {
  if (entry.has("count")) entry.fail("count", "cannot be given with min_count and max_count (KLD-adaptive counts)");
  MclSettings::Kld& kld = s->mcl.kld;
  kld.enabled = true;
  kld.min_count = static_cast<std::size_t>(entry.integer("min_count", static_cast<std::int64_t>(kld.min_count), 2, kMostSamples));
  kld.max_count = static_cast<std::size_t>(entry.integer("max_count", static_cast<std::int64_t>(kld.max_count), 2, kMostSamples));
  if (kld.max_count < kld.min_count) entry.fail("max_count", "must be at least min_count (" + std::to_string(kld.min_count) + ")");
  if (entry.has("kld")) {
    YamlMap k = entry.map("kld");
    kld.epsilon = k.number("epsilon", kld.epsilon, {1e-6, 1.0, false});
    kld.delta = k.number("delta", kld.delta, {1e-9, 0.5, false});
    kld.bins.cell_m = k.number("cell_m", kld.bins.cell_m, {1e-3, 1e3, false});
    kld.bins.heading_rad = k.number("heading_rad", kld.bins.heading_rad, {1e-3, 2.0 * M_PI, false});
    k.finish();
  }
  s->samples.count = kld.max_count;  // the set starts at its most
}

void read_recovery(YamlMap recovery, const SonarSettings& sonar, MclSettings* m) {
  m->recovery = choice(recovery, "method", MclSettings::RecoveryMethod::kConsistencyTest,
                       {{"consistency_test", MclSettings::RecoveryMethod::kConsistencyTest},
                        {"augmented_mcl", MclSettings::RecoveryMethod::kAugmentedMcl},
                        {"none", MclSettings::RecoveryMethod::kNone}});
  if (m->recovery == MclSettings::RecoveryMethod::kConsistencyTest) {
    const bool laser = m->sensor == MclSettings::Sensor::kLaser;
    if (laser && m->laser.model != LaserModelSettings::Model::kLikelihoodField) {
      recovery.fail("method", "on the laser, consistency_test expects the likelihood field's moments (laser_model: {type: likelihood_field})");
    }
    ConsistencyMonitorSettings& t = m->recovery_test;
    t.window_readings = recovery.number("window_readings", t.window_readings, {2.0, 1e6, false});
    t.z = recovery.number("z", t.z, {0.0, 40.0, true});
    t.slow_window_readings = recovery.number("slow_window_readings", t.slow_window_readings, {2.0, 1e6, false});
    t.slow_z = recovery.number("slow_z", t.slow_z, {0.0, 40.0, true});
    t.false_alarms_per_hour = recovery.number("false_alarms_per_hour", t.false_alarms_per_hour, {0.0, 1e6, true});
    // The ring's rate: one reading a slot, unless the scenario says otherwise
    // (a replayed log's own rate); on the laser, the scanner's (0 here: the filter knows it).
    t.readings_per_second = recovery.number("readings_per_second", laser ? 0.0 : 1.0 / sonar.slot_s, {0.0, 1e6, true});
    if (recovery.has("sensor")) {
      if (!laser) recovery.fail("sensor", "is the laser's ranges' model (sensor: laser); the sonar test uses the sonar model");
      YamlMap sensor = recovery.map("sensor");
      LaserBeamModelParameters beam = m->laser.beam;  // what it does not say is the laser model's
      read_laser_beam_parameters(sensor, &beam);
      sensor.finish();
      m->laser_test_sensor = beam;
    }
    m->recovery_injected_share = recovery.number("injected_share", m->recovery_injected_share, {0.0, 1.0, true});
    m->recovery_spread_m = recovery.number("spread_m", m->recovery_spread_m, kPositive);
  } else if (m->recovery == MclSettings::RecoveryMethod::kAugmentedMcl) {
    m->recovery_alpha_slow = recovery.number("alpha_slow", m->recovery_alpha_slow, {0.0, 1.0, true});
    m->recovery_alpha_fast = recovery.number("alpha_fast", m->recovery_alpha_fast, {0.0, 1.0, true});
    m->recovery_ratio_threshold = recovery.number("ratio_threshold", m->recovery_ratio_threshold, {0.0, 1.0, true});
    if (!(m->recovery_alpha_fast > m->recovery_alpha_slow)) recovery.fail("alpha_fast", "must be larger than alpha_slow");
  }
  recovery.finish();
}

MclTypeSettings read_mcl(YamlMap& entry, const EstimatorReading& reading) {
  MclTypeSettings s;
  const OdometryBelief belief = read_odometry_belief(entry);
  s.correction = belief.correction;
  s.error_model = belief.error_model;
  s.samples = read_sampled_pose_settings(entry);
  MclSettings& m = s.mcl;
  read_sonar_belief(entry, reading.sonar, &m);
  m.sensor = choice(entry, "sensor", m.sensor, {{"sonar", MclSettings::Sensor::kSonar}, {"laser", MclSettings::Sensor::kLaser}});
  if (entry.has("laser_model")) {
    if (m.sensor != MclSettings::Sensor::kLaser) entry.fail("laser_model", "needs sensor: laser");
    read_laser_model(entry.map("laser_model"), &m.laser);
  }
  m.resample_ess_fraction = entry.number("resample_ess_fraction", m.resample_ess_fraction, {0.0, 1.0, false});
  m.roughening = entry.number("roughening", m.roughening, kNonNegative);
  m.global = entry.boolean("global", m.global);
  m.clearance_m = entry.number("clearance_m", m.clearance_m, kNonNegative);
  m.threads = static_cast<int>(entry.integer("threads", m.threads, 0, ParallelBlocks::kMostThreads));
  if (entry.has("min_count") || entry.has("max_count") || entry.has("kld")) read_kld(entry, &s);
  if (entry.has("recovery")) read_recovery(entry.map("recovery"), reading.sonar, &m);
  return s;
}

// The filter's grids fit over the map, and a global start has somewhere to
// spread its samples (else it would start at the known pose, unannounced).
// The free space is laid out here for maps of up to 10^6 cells (a few
// milliseconds); a larger map's is checked when the filter is built, before
// the run starts (std::invalid_argument from its constructor).
void check_map(const WorldDescription& world, const MclSettings& settings, YamlMap& entry) {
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

void check_mcl(const EstimatorConfig& config, const EstimatorSetupFacts& facts, YamlMap entry) {
  const MclSettings& m = config.settings_as<MclTypeSettings>()->mcl;
  if (m.sensor == MclSettings::Sensor::kSonar && !facts.sonar_runs) {
    facts.root.fail("estimators", config.name + ": an mcl estimator needs the robot's sonars (a `sonar:` block)");
  }
  if (m.sensor == MclSettings::Sensor::kLaser && !facts.laser_runs) {
    facts.root.fail("estimators", config.name + ": an mcl estimator on the laser needs the robot's laser (a `laser:` block)");
  }
  if (!facts.world) facts.root.fail("estimators", config.name + ": an mcl estimator needs a `world:`, the map it localizes in");
  check_map(*facts.world, m, entry);
}

std::unique_ptr<PoseEstimator> make_mcl(const EstimatorContext& context, const MclTypeSettings& settings) {
  MclSettings mcl = settings.mcl;
  if (mcl.threads == 0) mcl.threads = std::min(8, available_cores());
  auto filter = std::make_unique<MonteCarloLocalization>(
      context.name, context.geometry, settings.error_model, settings.correction, context.X_map_base_start,
      settings.samples, context.random_stream(), context.map, context.sonars.X_base_sonar, mcl, context.laser);
  // A global start spreads over the free space; a known one by the start's covariance, if any.
  if (!mcl.global && !context.start_covariance.isZero()) filter->spread_start(context.start_covariance);
  return filter;
}

// The cells of the grids the filter builds over the map (free space, then
// its cone table: a row for each cell, at worst, of every heading).
std::vector<HeldMemory> mcl_memory(const EstimatorConfig& config, const WorldDescription& world) {
  const MclTypeSettings& s = *config.settings_as<MclTypeSettings>();
  const double cells = FreeSpace::cells_over(build_map(world), s.mcl.map_cell_m);
  const double headings = std::max(4.0, std::round(2.0 * M_PI / s.mcl.heading_step_rad));
  char cell[32];
  std::snprintf(cell, sizeof cell, "%.6g", s.mcl.map_cell_m);
  return {sample_set_memory(config.name, s.samples),
          {cells * (kFreeSpaceBytesPerCell + headings * kConeEntryBytes),
           "estimators." + config.name + "'s map tables over the world at " + cell + " m cells"}};
}

}  // namespace

const EstimatorType& mcl_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("mcl", read_mcl, make_mcl);
    t.localizes = EstimatorType::Localizes::kAlways;
    t.needs_map = true;
    t.check = check_mcl;
    t.held_memory = mcl_memory;
    t.use_one_thread = [](EstimatorConfig* config) {
      MclSettings& mcl = config->settings_as<MclTypeSettings>()->mcl;
      if (mcl.threads == 0) mcl.threads = 1;
    };
    return t;
  }();
  return type;
}

}  // namespace driftlab
