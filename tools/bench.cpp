// SPDX-License-Identifier: Apache-2.0
#include "tools/bench.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "estimators/consistency_monitor.h"
#include "estimators/gaussian_pose.h"
#include "estimators/free_space.h"
#include "estimators/laser_likelihood.h"
#include "estimators/laser_weigher.h"
#include "estimators/parallel_blocks.h"
#include "estimators/map_ray_caster.h"
#include "estimators/monte_carlo_localization.h"
#include "estimators/planar_pose.h"
#include "estimators/random_stream.h"
#include "sim/config/install_layout.h"
#include "sim/estimator_types/mcl_type.h"
#include "sim/logs/trajectory_score.h"
#include "sim/model/world_map.h"
#include "estimators/normal_sampler.h"
#include "estimators/sampled_pose.h"
#include "estimators/simd_path.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "estimators/statistics.h"
#include "sim/physics/laser_scanner.h"
#include "sim/physics/physics_world.h"
#include "sim/model/robot_description.h"
#include "sim/physics/robot_body.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "tools/bag_bench.h"
#include "tools/external_bench.h"
#include "tools/fixed_cost_bench.h"

extern char** environ;

namespace driftlab {

namespace {

// The same world and robot stepped for the same number of steps, the motors
// fed the run's own setpoints (so contacts and collisions are the run's): no
// controller, encoders, estimators or recording.
double bare_loop_seconds(const Scenario& scenario, const std::vector<WheelSpeedSetpoints>& setpoints) {
  const auto start = std::chrono::steady_clock::now();
  PhysicsWorld physics(scenario.world, scenario.physics);
  RobotBody robot(physics, scenario.robot, scenario.X_map_base_start, scenario.robot_errors);
  const std::int64_t steps = scenario.total_steps();
  const std::int64_t control_every = scenario.steps_per_control_update();
  for (std::int64_t i = 0; i < steps; ++i) {
    if (i % control_every == 0) {
      const WheelSpeedSetpoints& next = setpoints[static_cast<std::size_t>(i / control_every)];
      robot.set_wheel_speed_targets(next.left_rad_s, next.right_rad_s, static_cast<int>(control_every));
    }
    physics.step();
    robot.after_step();
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Eq 4.19 on 10 million encoder increments of a gentle arc.
double gaussian_updates_per_second() {
  const OdometryErrorModel model{1e-6, 6e-6, 3.6e-5};
  const OdometryIncrement increment{0.004, 0.001, 0.0};
  GaussianPose pose;
  const int updates = 10'000'000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) pose = propagate(pose, increment, model);
  const double seconds = seconds_since(start);
  if (!std::isfinite(pose.covariance.trace())) std::printf("(non-finite covariance)\n");  // keeps the loop
  return updates / seconds;
}

// Eq 3-4 to 3-7: 1000 samples moved 20,000 times.
double sampled_motions_per_second() {
  const OdometryErrorModel model{1e-6, 6e-6, 3.6e-5};
  const SampledMotion motion{{0.05, 0.01, 0.005}, 0.05, 0.01};
  SampleSet samples(std::vector<Pose2>(1000));
  RandomStream random(1, "bench");
  const int moves = 20'000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < moves; ++i) sample_motion(samples, motion, model, random);
  const double seconds = seconds_since(start);
  if (!std::isfinite(samples.poses()[0].x_m)) std::printf("(non-finite sample)\n");
  return static_cast<double>(moves) * static_cast<double>(samples.size()) / seconds;
}

// `count` points drawn uniformly over the map's bounds.
std::vector<Eigen::Vector2d> points_in_bounds(const Map2D& map, std::size_t count, RandomStream& random) {
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  map.bounds(&lo, &hi);
  std::vector<Eigen::Vector2d> points(count);
  for (Eigen::Vector2d& point : points) {
    point = lo + Eigen::Vector2d(random.uniform01() * (hi - lo).x(), random.uniform01() * (hi - lo).y());
  }
  return points;
}

// Rays per second through the world's 2-D map: random origins in the map's
// bounds, random directions, 8 m range; by the grid walk or by every segment.
double rays_per_second(const WorldDescription& world, bool grid) {
  const Map2D map = build_map(world);
  const MapRayCaster caster(map);
  RandomStream random(1, "bench_rays");
  std::vector<std::pair<Eigen::Vector2d, double>> rays;
  for (const Eigen::Vector2d& origin : points_in_bounds(map, grid ? 2'000'000 : 200'000, random)) {
    rays.emplace_back(origin, 2.0 * M_PI * random.uniform01());
  }
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& [origin, angle] : rays) {
    checksum += (grid ? caster.cast(origin, angle, 8.0) : caster.cast_every_segment(origin, angle, 8.0)).distance_m;
  }
  const double seconds = seconds_since(start);
  if (!std::isfinite(checksum)) std::printf("(non-finite distance)\n");
  return static_cast<double>(rays.size()) / seconds;
}

// Rays per second for a circle of 72 from each of 20,000 random origins in
// the world's bounds, 5 m range (a sonar cone table's cells): ray by ray
// (first_hit) or the circle at once among the segments within range of
// the origin (first_hits_around), the same answers.
double circle_rays_per_second(const WorldDescription& world, bool at_once) {
  const Map2D map = build_map(world);
  const MapRayCaster caster(map);
  RandomStream random(2, "bench_circles");
  const std::vector<Eigen::Vector2d> origins = points_in_bounds(map, 20'000, random);
  const std::vector<Eigen::Vector2d> circle = MapRayCaster::circle_directions(72);
  std::vector<MapRayCaster::CircleHit> hits(circle.size());
  std::vector<std::uint32_t> near;
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (const Eigen::Vector2d& origin : origins) {
    if (at_once) {
      caster.segments_within(origin, origin, 5.0, &near);
      caster.first_hits_around(origin, circle, 5.0, &near, &hits);
    } else {
      for (std::size_t k = 0; k < circle.size(); ++k) {
        hits[k].hit = caster.first_hit(origin, circle[k], 5.0, &hits[k].t, &hits[k].segment);
      }
    }
    for (const MapRayCaster::CircleHit& hit : hits) checksum += hit.hit ? hit.t : 0.0;
  }
  const double seconds = seconds_since(start);
  if (!std::isfinite(checksum)) std::printf("(non-finite distance)\n");
  return static_cast<double>(origins.size() * circle.size()) / seconds;
}

// The sonar sensor update of Markov localization on the office map with
// 10,000 samples, no resampling, so every reading weighs the same set:
// spread over the free space (the hardest case for the cone table's cache)
// or all at one pose in the main corridor (the easiest), on `threads`
// threads, with the cone table prefetched and the set in its cell order,
// or neither (the memory access of the update before either). Returns
// particle-beam evaluations per second; `table_s` and `table_bytes` receive
// the cone table's build time and size, `fixed_us` the reading's fixed part
// (tabulating its likelihood row).
struct BeamBench {
  bool spread = true;
  int threads = 1;
  bool prefetch_in_cell_order = true;
};
// What a process builds once and shares between filters (the cone table,
// the consistency test's calibration), let go: what follows is timed as a
// run of its own would make it.
void forget_remembered() {
  SonarConeTable::forget_shared();
  ConsistencyMonitor::forget_calibrations();
}

// The office map and the Pioneer's sonar ring, and a filter of 10,000
// samples on them with office_global's sonar model.
struct OfficeSonarInputs {
  std::shared_ptr<const Map2D> map;
  RobotDescription robot;
  std::vector<Pose2> sonars;
};
OfficeSonarInputs office_sonar_inputs() {
  OfficeSonarInputs in;
  in.map = std::make_shared<const Map2D>(build_map(load_world(shipped_file("worlds/office.yaml"))));
  in.robot = load_robot(shipped_file("robots/pioneer3dx.urdf"));
  for (const SonarMount& mount : in.robot.sonars) in.sonars.push_back(planar(mount.X_base_sonar));
  return in;
}
MclSettings office_sonar_settings() {
  MclSettings settings;
  settings.sonar_model.range_sigma_m = 0.1;
  settings.sonar_model.uniform_weight = 0.2;
  return settings;
}
std::unique_ptr<MonteCarloLocalization> office_sonar_filter(const OfficeSonarInputs& in, const MclSettings& settings) {
  SampledPoseSettings samples;
  samples.count = 10'000;
  return std::make_unique<MonteCarloLocalization>("bench", in.robot.nominal_geometry(), OdometryErrorModel{1e-4, 1e-3, 1e-3},
                                                  OdometryCorrection{}, Pose2{-4.0, 0.2, 0.0}, samples,
                                                  RandomStream(1, "bench_mcl"), in.map, in.sonars, settings);
}

// office_global's filter built whole, its consistency test armed: the cone
// table beside the test's calibration and the row's moments (seconds).
double armed_filter_build_seconds() {
  const OfficeSonarInputs in = office_sonar_inputs();
  MclSettings settings = office_sonar_settings();
  settings.global = true;
  settings.recovery = MclSettings::RecoveryMethod::kConsistencyTest;
  forget_remembered();
  const auto built = std::chrono::steady_clock::now();
  const auto filter = office_sonar_filter(in, settings);
  return seconds_since(built);
}

double beam_evaluations_per_second(const BeamBench& bench, double* table_s, std::size_t* table_bytes, double* fixed_us) {
  const OfficeSonarInputs in = office_sonar_inputs();
  MclSettings settings = office_sonar_settings();
  settings.global = bench.spread;
  settings.resample_ess_fraction = 0.0;
  settings.threads = bench.threads;
  settings.prefetch = settings.cell_order = bench.prefetch_in_cell_order;
  forget_remembered();
  const auto built = std::chrono::steady_clock::now();
  const std::unique_ptr<MonteCarloLocalization> made = office_sonar_filter(in, settings);
  *table_s = seconds_since(built);
  MonteCarloLocalization& filter = *made;
  const std::size_t count = filter.sample_set()->size();
  const std::vector<Pose2>& sonars = in.sonars;
  *table_bytes = filter.cone_table().memory_bytes();
  const int readings = 400;
  RandomStream random(2, "bench_readings");
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < readings; ++k) {
    filter.on_sonar({0.04 * k, k % static_cast<int>(sonars.size()), 0.3 + 4.0 * random.uniform01(), false});
  }
  const double seconds = seconds_since(start);
  // The fixed part alone: the same readings' rows, tabulated again.
  SonarLikelihoodRow row{SonarModel(settings.sonar_model)};
  RandomStream again(2, "bench_readings");
  const auto rows = std::chrono::steady_clock::now();
  for (int k = 0; k < readings; ++k) row.set_reading(0.3 + 4.0 * again.uniform01());
  *fixed_us = seconds_since(rows) / readings * 1e6;
  return static_cast<double>(readings) * static_cast<double>(count) / seconds;
}

// Normal draws a second by each sampler, and the Kolmogorov–Smirnov distance
// of 10^6 of them from Φ (the exact sampler's own is sampling noise, about
// 0.9/√n = 0.0009 at 95%).
void normal_sampler_figures(NormalSamplerKind kind, double* draws_per_second, double* ks_distance) {
  const NormalSampler sampler(kind);
  RandomStream random(3, "bench_normal");
  const int n = 1'000'000;
  std::vector<double> draws(n);
  const auto start = std::chrono::steady_clock::now();
  for (double& z : draws) z = sampler(random, 0.0, 1.0);
  *draws_per_second = n / seconds_since(start);
  std::sort(draws.begin(), draws.end());
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = normal_cdf(draws[static_cast<std::size_t>(i)]);
    worst = std::max({worst, std::abs(phi - static_cast<double>(i) / n), std::abs(phi - static_cast<double>(i + 1) / n)});
  }
  *ks_distance = worst;
}

// The CPU time of every thread of this process so far, user and system.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// A full run of office_global (global localization with every sonar reading
// used) at a given sample count on `threads` threads: its real-time factor,
// the cone table's build and the consistency test's calibration included,
// as a run of its own makes them, or `remembered` from the run before, as a
// sweep's worker has them from its second seed on. `cores`, when given, gets
// the CPU time the run took over its wall time: how many cores it kept busy.
double office_global_real_time_factor(std::size_t count, int threads, bool remembered = false, double* cores = nullptr) {
  Scenario scenario = load_scenario(shipped_file("scenarios/office_global.yaml"));
  for (EstimatorConfig& estimator : scenario.estimators) {
    if (auto* mcl = estimator.settings_as<MclTypeSettings>()) mcl->samples.count = count, mcl->mcl.threads = threads;
  }
  if (!remembered) forget_remembered();
  const double cpu_before = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  const double real_time_factor = run_scenario(scenario).real_time_factor();
  if (cores) *cores = (process_cpu_seconds() - cpu_before) / seconds_since(start);
  return real_time_factor;
}

// The laser's figures in office.yaml, on one core: a scan simulated in
// Bullet (181 rays and the beam model's draws), and each filter model's
// particle·beam evaluations a second over 10,000 poses spread over the free
// space, 30 beams of a real scan each for the field, 10 for the beam model.
struct LaserBench {
  double scan_us = 0.0;
  // The field's kernel and the filter's whole update, by each vector path
  // this processor has, narrowest first.
  std::vector<std::pair<SimdPath, double>> field_evaluations_per_second, update_evaluations_per_second;
  double beam_evaluations_per_second = 0.0;
  double field_build_s = 0.0;
  std::size_t field_bytes = 0;
};

// The filter's whole laser update (LaserWeigher::weigh_scan: each sample's
// scanner pose and heading, the free-space test, Σ log p by the field over
// 30 beams, the weights' exponentials and their sum) on one thread by
// `path`, over `poses` with equal weights each time: particle·beam
// evaluations a second.
double laser_update_evaluations_per_second(const Map2D& map, const LaserGeometry& laser, const LaserScan& scan,
                                           const std::vector<Pose2>& poses, SimdPath path) {
  const MclSettings mcl;
  const FreeSpace space(map, mcl.map_cell_m, mcl.clearance_m);
  LaserModelSettings ls;
  ls.max_beams = 30;
  SampledPoseSettings every_scan;
  every_scan.update_distance_m = every_scan.update_angle_rad = 0.0;
  LaserWeigher weigher(map, space, laser, ls, every_scan);
  weigher.use_simd_path(path);
  SampleSet samples(poses);
  ParallelBlocks one_thread(1);
  const WeighingSet set{samples, one_thread, Pose2{}, Pose2{}};
  const int rounds = 60;
  double seconds = 0.0, checksum = 0.0;
  for (int r = 0; r < rounds; ++r) {
    std::fill(samples.mutable_weights().begin(), samples.mutable_weights().end(), 1.0);
    const auto start = std::chrono::steady_clock::now();
    checksum += weigher.weigh_scan(scan, set).total.weight;
    seconds += seconds_since(start);
  }
  if (!std::isfinite(checksum)) std::printf("(non-finite weights)\n");  // keeps the loop
  return static_cast<double>(rounds) * static_cast<double>(poses.size()) * static_cast<double>(weigher.beams_used()) /
         seconds;
}

LaserBench laser_figures() {
  LaserBench out;
  const WorldDescription world = load_world(shipped_file("worlds/office.yaml"));
  const RobotDescription robot = load_robot(shipped_file("robots/pioneer3dx.urdf"));
  PhysicsWorld physics(world, PhysicsSettings{});
  LaserSettings settings;
  settings.enabled = true;
  LaserScanner scanner(physics, robot, settings, RandomStream(1, "bench/laser"));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(-4.0, 0.2, 0.0);
  LaserScan scan;
  const int scans = 2000;
  auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < scans; ++k) scan = scanner.scan(0.1 * k, X);
  out.scan_us = seconds_since(start) / scans * 1e6;
  const Map2D map = build_map(world);
  const FreeSpace space(map, 0.1, 0.2);
  RandomStream random(2, "bench/laser_poses");
  std::vector<Pose2> poses(10000);
  for (Pose2& p : poses) p = space.sample_pose(random);
  for (const auto model : {LaserModelSettings::Model::kLikelihoodField, LaserModelSettings::Model::kBeam}) {
    LaserModelSettings ls;
    ls.model = model;
    ls.max_beams = model == LaserModelSettings::Model::kBeam ? 10 : 30;
    start = std::chrono::steady_clock::now();
    LaserLikelihood likelihood(map, scanner.geometry(), ls);
    if (model == LaserModelSettings::Model::kLikelihoodField) {
      out.field_build_s = seconds_since(start);
      out.field_bytes = likelihood.field()->bytes();
    }
    likelihood.set_scan(scan);
    const int rounds = model == LaserModelSettings::Model::kBeam ? 3 : 60;
    // A filter has each sample's scanner pose, sine and cosine at hand (its table): not timed here.
    std::vector<double> xs, ys, cosines, sines, sums(poses.size());
    for (const Pose2& p : poses) {
      xs.push_back(p.x_m), ys.push_back(p.y_m), cosines.push_back(std::cos(p.theta_rad)), sines.push_back(std::sin(p.theta_rad));
    }
    const ScannerPoses at{xs.data(), ys.data(), cosines.data(), sines.data(), poses.size()};
    const bool field = model == LaserModelSettings::Model::kLikelihoodField;
    for (const SimdPath path : field ? simd_paths_available() : std::vector<SimdPath>{SimdPath::kScalar}) {
      likelihood.use_simd_path(path);
      double checksum = 0.0;
      start = std::chrono::steady_clock::now();
      for (int r = 0; r < rounds; ++r) {
        likelihood.log_likelihoods(at, sums.data());
        checksum += sums[static_cast<std::size_t>(r) % sums.size()];
      }
      const double rate = static_cast<double>(rounds) * static_cast<double>(poses.size()) *
                          static_cast<double>(likelihood.beams_used()) / seconds_since(start);
      if (!std::isfinite(checksum)) std::printf("(non-finite likelihood)\n");  // keeps the loop
      if (field) {
        out.field_evaluations_per_second.emplace_back(path, rate);
      } else {
        out.beam_evaluations_per_second = rate;
      }
    }
  }
  for (const SimdPath path : simd_paths_available()) {
    out.update_evaluations_per_second.emplace_back(
        path, laser_update_evaluations_per_second(map, scanner.geometry(), scan, poses, path));
  }
  return out;
}

double scenario_real_time_factor(const std::string& name) {
  return run_scenario(load_scenario(shipped_file("scenarios/" + name + ".yaml"))).real_time_factor();
}

// `driftlab score`'s work on a million poses at 100 Hz in memory: matching
// by nearest stamp, the SE(2) alignment, evo's APE and RPE and driftlab's
// metrics with a covariance a pose; with `offset_search_s`, the time offset
// estimated within ± that first. Its wall time, s.
double score_seconds(std::size_t poses, double offset_search_s = 0.0) {
  RandomStream random(3, "bench_score");
  TrajectoryFile truth, estimate;
  truth.path = "truth", estimate.path = estimate.name = "estimate";
  Pose2 at;
  for (std::size_t i = 0; i < poses; ++i) {
    const double t = 0.01 * static_cast<double>(i);
    at = at.compose({0.005, 0.0, random.normal(0.0, 0.01)});
    truth.poses.push_back({t, at});
    estimate.poses.push_back({t + random.normal(0.0, 0.001), {at.x_m + 1.0 + random.normal(0.0, 0.02), at.y_m - 2.0, at.theta_rad}});
    if (i > 0 && !(estimate.poses[i].t_s > estimate.poses[i - 1].t_s)) estimate.poses[i].t_s = estimate.poses[i - 1].t_s + 1e-6;
    estimate.covariances.push_back(Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal());
  }
  ScoreSettings settings;
  settings.alignment = TrajectoryAlignment::kSe2;
  settings.offset_search_s = offset_search_s;
  const auto start = std::chrono::steady_clock::now();
  const TrajectoryScore score = score_trajectory(truth, estimate, settings);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return score.matched == 0 ? 0.0 : seconds;
}

}  // namespace

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// This executable run with `args`, its output thrown away; its wall seconds.
double driftlab_command_seconds(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string self = "/proc/self/exe";
  argv.push_back(self.data());
  std::vector<std::string> copies = args;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("bench: cannot start driftlab");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  const double seconds = seconds_since(start);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string command = "driftlab";
    for (const std::string& a : args) command += " " + a;
    throw std::runtime_error("bench: `" + command + "` failed");
  }
  return seconds;
}

BenchFolder::BenchFolder(const std::string& name) {
  std::string folder_template = "/tmp/driftlab-" + name + "-XXXXXX";
  if (!::mkdtemp(folder_template.data())) throw std::runtime_error("bench: cannot make a temporary folder");
  path_ = folder_template;
}

BenchFolder::~BenchFolder() {
  std::error_code error;
  std::filesystem::remove_all(path_, error);
}

std::string shipped_file(const std::string& relative) {
  const std::string folder = shipped_data_folder();
  if (folder.empty()) {
    throw std::runtime_error("bench: the shipped scenarios are neither in this install's share/driftlab nor in the "
                             "source tree it was built from (reinstall driftlab)");
  }
  return folder + "/" + relative;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Long: the bench's rows, printed in the order of docs/benchmarks.md's table.
int run_bench(const std::string& scenario_path, int repeats) {
  const Scenario scenario = load_scenario(scenario_path);
  // Snapshot rendering: 21 frames of the scenario at its snapshot size; the
  // first (which warms up Mesa's shader compiler) is left out.
  Scenario with_snapshots = scenario;
  with_snapshots.snapshots = {{SnapshotRequest::Kind::kEvery, scenario.duration_s / 20.0}};
  std::vector<double> render_ms;
  for (const Snapshot& snapshot : run_scenario(with_snapshots).snapshots) render_ms.push_back(snapshot.render_ms);
  if (!render_ms.empty()) render_ms.erase(render_ms.begin());
  Scenario plain = scenario;
  plain.snapshots.clear();

  std::vector<WheelSpeedSetpoints> setpoints;
  RunOptions keep;
  keep.wheel_setpoints = &setpoints;
  run_scenario(plain, keep);
  std::vector<double> runner_s, bare_s;
  for (int i = 0; i < repeats; ++i) {
    forget_remembered();  // each run as a run of its own
    runner_s.push_back(run_scenario(plain).wall_time_s);
    bare_s.push_back(bare_loop_seconds(scenario, setpoints));
  }
  const double runner = median(runner_s), bare = median(bare_s);
  const double steps = static_cast<double>(scenario.total_steps());
  std::printf("driftlab bench: %s, %.1f s simulated, %.0f steps of %.4f s, median of %d (runs without snapshots)\n",
              scenario.name.c_str(), scenario.duration_s, steps, scenario.physics.step_s, repeats);
  std::printf("  %-28s %10s %12s %12s\n", "", "wall s", "steps/s", "x real time");
  std::printf("  %-28s %10.3f %12.0f %12.1f\n", "scenario (full runner)", runner, steps / runner,
              scenario.duration_s / runner);
  std::printf("  %-28s %10.3f %12.0f %12.1f\n", "bare Bullet loop", bare, steps / bare, scenario.duration_s / bare);
  std::printf("  runner overhead over the bare loop: %+.1f%%\n", 100.0 * (runner / bare - 1.0));
  std::vector<double> gaussian, sampled;
  for (int i = 0; i < repeats; ++i) {
    gaussian.push_back(gaussian_updates_per_second());
    sampled.push_back(sampled_motions_per_second());
  }
  std::printf("  Gaussian pose, Eq 4.19:           %6.1f million increments per second (one core)\n",
              median(gaussian) / 1e6);
  std::printf("  sampling motion model, Eq 3-4-7:  %6.1f million samples per second (one core)\n",
              median(sampled) / 1e6);
  std::printf("  ray casting in '%s' (%zu segments): grid walk %.1f, every segment %.2f million rays per second\n",
              scenario.world.name.c_str(), build_map(scenario.world).segments().size(),
              rays_per_second(scenario.world, true) / 1e6, rays_per_second(scenario.world, false) / 1e6);
  std::printf("    a circle of 72 from a point, 5 m (a cone table's cell): ray by ray %.1f, the circle at once %.1f million rays per second\n",
              circle_rays_per_second(scenario.world, false) / 1e6, circle_rays_per_second(scenario.world, true) / 1e6);
  // The sonar update three ways, in the same run: one core in the
  // resampled order without prefetching (the update's memory access before
  // either), one core, two.
  const BeamBench kinds[] = {{true, 1, false}, {true, 1, true}, {true, 2, true},
                             {false, 1, false}, {false, 1, true}, {false, 2, true}};
  std::vector<std::vector<double>> beams(6);
  std::vector<double> table_s, armed_s, fixed_us, global_1, global_2, global_2_cores, global_remembered;
  std::size_t table_bytes = 0;
  for (int i = 0; i < repeats; ++i) {
    double seconds = 0.0, fixed = 0.0;
    for (std::size_t k = 0; k < 6; ++k) beams[k].push_back(beam_evaluations_per_second(kinds[k], &seconds, &table_bytes, &fixed));
    table_s.push_back(seconds);
    armed_s.push_back(armed_filter_build_seconds());
    fixed_us.push_back(fixed);
    global_1.push_back(office_global_real_time_factor(10'000, 1));
    double cores = 0.0;
    global_2.push_back(office_global_real_time_factor(10'000, 2, false, &cores));
    global_2_cores.push_back(cores);
    global_remembered.push_back(office_global_real_time_factor(10'000, 2, true));
  }
  std::printf("  sonar sensor update, office.yaml, million particle-beam evaluations per second, 10,000 samples:\n"
              "                                    spread over free space: %5.1f one core, drawn order, no prefetching; %5.1f one core; %5.1f two\n"
              "                                    all at one pose:        %5.1f one core, drawn order, no prefetching; %5.1f one core; %5.1f two\n",
              median(beams[0]) / 1e6, median(beams[1]) / 1e6, median(beams[2]) / 1e6, median(beams[3]) / 1e6,
              median(beams[4]) / 1e6, median(beams[5]) / 1e6);
  std::printf("  a reading's fixed part:           %6.1f us (tabulating its likelihood row, 532 distances: to 10σ past the max range)\n", median(fixed_us));
  std::printf("  sonar cone table, office.yaml:    %6.2f s to build (%u threads), %.1f MB\n", median(table_s),
              std::max(1u, std::min(4u, std::thread::hardware_concurrency())), static_cast<double>(table_bytes) / 1e6);
  std::printf("  office_global's filter, built:    %6.2f s (its cone table beside its consistency test's calibration and its row's moments)\n",
              median(armed_s));
  std::printf("  localization sample:              %6zu bytes at rest (pose %zu, weight %zu), %zu from the first resampling on"
              " (a second pose array), %zu at most while resampling KLD-adaptively (a cumulative weight and a bin slot pair);"
              " and %zu bytes a block of %zu samples (its random stream)\n",
              sizeof(Pose2) + sizeof(double), sizeof(Pose2), sizeof(double), 2 * sizeof(Pose2) + sizeof(double),
              2 * sizeof(Pose2) + 2 * sizeof(double) + 2 * sizeof(std::uint64_t), sizeof(RandomStream), kSampleBlock);
  std::printf("  office_global, full run:          %6.1fx real time with 10,000 samples on one core, %.1fx on two; %.1fx with 50,000 on two (once)\n"
              "                                    %6.1fx with 10,000 on two, its cone table and calibration remembered (a sweep's seeds after its first)\n"
              "                                    %6.2f cores busy on two (CPU time over wall time, idle threads' spinning included)\n",
              median(global_1), median(global_2), office_global_real_time_factor(50'000, 2), median(global_remembered),
              median(global_2_cores));
  for (const NormalSamplerKind kind : {NormalSamplerKind::kPolar, NormalSamplerKind::kTable}) {
    double rate = 0.0, ks = 0.0;
    normal_sampler_figures(kind, &rate, &ks);
    std::printf("  normal_sampler %-6s            %6.1f million draws per second; Kolmogorov-Smirnov distance of 10^6 draws from the normal %.4f\n",
                kind == NormalSamplerKind::kPolar ? "polar:" : "table:", rate / 1e6, ks);
  }
  {
    std::vector<double> scan_us, beam, laser_rtf;
    std::vector<LaserBench> runs;
    for (int r = 0; r < repeats; ++r) {
      runs.push_back(laser_figures());
      scan_us.push_back(runs.back().scan_us);
      beam.push_back(runs.back().beam_evaluations_per_second);
      laser_rtf.push_back(scenario_real_time_factor("office_global_laser"));
    }
    // The median over the repeats of row k of a per-path list.
    const auto median_of = [&](auto member, std::size_t k) {
      std::vector<double> rates;
      for (const LaserBench& run : runs) rates.push_back((run.*member)[k].second);
      return median(rates);
    };
    std::printf("  laser scan, office.yaml:          %6.1f us to simulate (181 Bullet rays, the beam model's draws)\n", median(scan_us));
    std::printf("  laser update, office.yaml, on one core, 10,000 poses over the free space, 30 beams (10 for the beam model):\n"
                "                                    million particle-beam evaluations a second, and ns each\n");
    for (std::size_t k = 0; k < runs.back().field_evaluations_per_second.size(); ++k) {
      const double rate = median_of(&LaserBench::field_evaluations_per_second, k);
      std::printf("    field's kernel, %-7s          %6.1f  %5.2f ns  (Σ log p at given scanner poses)\n",
                  (std::string(simd_path_name(runs.back().field_evaluations_per_second[k].first)) + ":").c_str(),
                  rate / 1e6, 1e9 / rate);
    }
    for (std::size_t k = 0; k < runs.back().update_evaluations_per_second.size(); ++k) {
      const double rate = median_of(&LaserBench::update_evaluations_per_second, k);
      const SimdPath path = runs.back().update_evaluations_per_second[k].first;
      std::printf("    filter's update, %-7s         %6.1f  %5.2f ns  (weigh_scan whole: scanner poses, free space, weights)%s\n",
                  (std::string(simd_path_name(path)) + ":").c_str(), rate / 1e6, 1e9 / rate,
                  path == best_simd_path() ? ", a filter's path here" : "");
    }
    std::printf("    the field's table:              %.2f s to build, %.1f MB\n"
                "    beam model's kernel:           %6.2f  %5.0f ns  (a ray cast each)\n",
                runs.back().field_build_s, static_cast<double>(runs.back().field_bytes) / 1e6, median(beam) / 1e6,
                1e9 / median(beam));
    std::printf("  office_global_laser, full run:    %6.1fx real time with 10,000 samples (the cores this process may use)\n",
                median(laser_rtf));
  }
  if (!render_ms.empty()) {
    std::printf("  snapshot %dx%d:                 %6.1f ms a frame, PNG encoding aside (median of %zu)\n",
                scenario.snapshot_options.width_px, scenario.snapshot_options.height_px, median(render_ms),
                render_ms.size());
  }
  std::vector<double> score_s;
  for (int i = 0; i < repeats; ++i) score_s.push_back(score_seconds(1'000'000));
  std::printf("  score, a million poses:           %6.2f s (nearest stamps, SE(2) alignment, APE, RPE, driftlab's metrics and NEES)\n",
              median(score_s));
  std::vector<double> offset_s;
  for (int i = 0; i < repeats; ++i) offset_s.push_back(score_seconds(1'000'000, 0.5));
  std::printf("  score with --estimate-offset 0.5:  %6.2f s (the same, the offset and its interval found first)\n", median(offset_s));
  print_bag_bench(repeats);
  print_external_estimator_bench(repeats);
  print_fixed_cost_bench(repeats);
  return 0;
}

}  // namespace driftlab
