#include "sim/log_replay.h"

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "sim/log_text.h"
#include "sim/run_snapshot.h"
#include "sim/sonar_log.h"
#include "sim/yaml_reader.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

// A replay's scenario part is read with a duration long enough for any log;
// the replay sets the real one from the log's span.
constexpr double kConfigDuration_s = 1e12;

std::string resolve(const std::string& config, const std::string& relative) {
  return (fs::path(config).parent_path() / relative).lexically_normal().string();
}

std::string full(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string relative_to(const std::string& file, const std::string& folder) {
  return fs::absolute(file).lexically_normal().lexically_relative(fs::absolute(folder).lexically_normal()).string();
}

}  // namespace

ReplayConfig load_replay_config(const std::string& path) {
  YAML::Node yaml = load_yaml_file(path);
  ReplayConfig c;
  YamlMap root(yaml, path, "");
  if (root.has("duration_s")) root.fail("duration_s", "is not read: a replay lasts as long as its log (end_s stops it earlier)");
  YamlMap odometry = root.map("odometry");
  c.odometry_file = resolve(path, odometry.required_string("file"));
  const std::string format = odometry.required_string("format");
  if (!parse_odometry_log_format(format, &c.odometry.format)) {
    odometry.fail("format", "must be ticks, increments or velocities, got '" + format + "'");
  }
  c.odometry.max_gap_s = odometry.number("max_gap_s", c.odometry.max_gap_s, kPositive);
  odometry.finish();
  if (root.has("truth")) {
    YamlMap truth = root.map("truth");
    c.truth_file = resolve(path, truth.required_string("file"));
    const std::string truth_format = truth.string("format", "plain");
    if (!parse_truth_log_format(truth_format, &c.truth_format)) truth.fail("format", "must be tum or plain, got '" + truth_format + "'");
    c.truth_max_gap_s = truth.number("max_gap_s", c.truth_max_gap_s, kPositive);
    truth.finish();
  }
  if (root.has("end_s")) c.end_s = root.required_number("end_s");
  c.start_given = root.has("start");
  if (root.has("sonar")) {
    YamlMap sonar = root.map("sonar");
    if (!sonar.has("file")) sonar.fail("file", "is required: the log of sonar readings (t_s transducer range_m [max_range [kind]])");
    c.sonar_file = resolve(path, sonar.required_string("file"));
    yaml["sonar"].remove("file");
  }
  for (const char* key : {"odometry", "truth", "end_s"}) yaml.remove(key);
  yaml["duration_s"] = kConfigDuration_s;
  c.scenario = read_replay_scenario(yaml, path);
  if (c.odometry.format == OdometryLogFormat::kTicks && !(c.scenario.robot.nominal_geometry().validate().empty())) {
    root.fail("robot", "ticks need the robot's wheel geometry: " + c.scenario.robot.nominal_geometry().validate());
  }
  return c;
}

RunResult replay_log(const ReplayConfig& config) {
  const auto wall_start = std::chrono::steady_clock::now();
  const OdometryLog odometry = read_odometry_log(config.odometry_file, config.odometry);
  const std::vector<SonarRecord> sonar =
      config.sonar_file.empty() ? std::vector<SonarRecord>{} : read_sonar_log(config.sonar_file, config.scenario);
  Trajectory truth;
  std::size_t truth_dropped = 0;
  if (!config.truth_file.empty()) {
    TruthLog log = read_truth_log(config.truth_file, config.truth_format);
    truth = std::move(log.poses);
    truth_dropped = log.dropped;
  }
  Scenario scenario = config.scenario;
  const double t0 = odometry.first_t_s;
  const double t_end = config.end_s.value_or(odometry.last_t_s);
  if (!(t_end >= t0)) {
    throw ConfigError({scenario.source_file, 0, 0}, "end_s (" + full(t_end) + ") is before the log's first stamp " + full(t0));
  }
  scenario.duration_s = t_end - t0;
  if (!config.start_given && !truth.empty()) {
    if (!interpolate_truth(truth, t0, config.truth_max_gap_s, &scenario.X_map_base_start)) {
      throw ConfigError({scenario.source_file, 0, 0}, "start is not given and the truth (" + full(truth.front().t_s) + " to " +
                                                          full(truth.back().t_s) + " s) does not cover the odometry's first stamp " +
                                                          full(t0) + " s: give start");
    }
  }
  std::vector<std::unique_ptr<PoseEstimator>> estimators = make_estimators(scenario);
  RunResult result = start_run_result(scenario, estimators);
  RunRecorder recorder(&result, estimators, !truth.empty());
  result.events = odometry.events;
  if (truth_dropped > 0) {
    result.events.push_back({t0, "log", std::to_string(truth_dropped) + " repeated or out-of-order truth stamps dropped"});
  }

  // Snapshot times from the start of the log; taken at the first record at or after each.
  std::vector<double> snapshot_times;
  for (const SnapshotRequest& request : scenario.snapshots) {
    if (request.kind == SnapshotRequest::Kind::kAt) snapshot_times.push_back(std::min(request.time_s, scenario.duration_s));
    if (request.kind == SnapshotRequest::Kind::kEnd) snapshot_times.push_back(scenario.duration_s);
    if (request.kind == SnapshotRequest::Kind::kEvery) {
      for (double t = request.time_s; t <= scenario.duration_s + 1e-9; t += request.time_s) snapshot_times.push_back(t);
    }
  }
  std::sort(snapshot_times.begin(), snapshot_times.end());
  const bool can_draw = !scenario.world.walls.empty() || !scenario.world.boxes.empty();
  if (!snapshot_times.empty() && !can_draw) {
    result.events.push_back({t0, "log", "no snapshots: the replay has no world to draw"});
    snapshot_times.clear();
  }
  std::size_t next_snapshot = 0;
  std::unique_ptr<SnapshotRenderer> renderer;

  const double period = scenario.record_period_s;
  const double tolerance = 1e-6 * period;  // stamps that are grid points up to rounding
  double last_recorded = -std::numeric_limits<double>::infinity();
  const auto record = [&](double t) {
    Pose2 truth_pose;
    if (!truth.empty() && !interpolate_truth(truth, t, config.truth_max_gap_s, &truth_pose)) return;
    recorder.record(t, truth.empty() ? nullptr : &truth_pose);
    last_recorded = t;
    while (next_snapshot < snapshot_times.size() && t - t0 + tolerance >= snapshot_times[next_snapshot]) {
      if (!renderer) {
        renderer = std::make_unique<SnapshotRenderer>(scenario.snapshot_options.width_px, scenario.snapshot_options.height_px);
      }
      result.snapshots.push_back(take_snapshot(*renderer, scenario, result, estimators, t));
      ++next_snapshot;
    }
  };
  std::size_t next_sonar = 0;
  // Sonar readings before t (inclusive: at t too) go in before the record at t.
  const auto feed_sonar = [&](double t, bool inclusive) {
    while (next_sonar < sonar.size() &&
           (sonar[next_sonar].reading.t_s < t || (inclusive && sonar[next_sonar].reading.t_s == t))) {
      for (auto& estimator : estimators) estimator->on_sonar(sonar[next_sonar].reading);
      recorder.add_sonar(sonar[next_sonar]);
      ++next_sonar;
    }
  };
  std::int64_t grid = 0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const double t = odometry.stamp(i);
    if (t > t_end) break;
    feed_sonar(t, false);
    for (auto& estimator : estimators) {
      if (odometry.format == OdometryLogFormat::kTicks) {
        estimator->on_encoder(odometry.ticks[i]);
      } else {
        estimator->on_odometry(t, odometry.increments[i].increment);
      }
    }
    feed_sonar(t, true);
    if (t + tolerance >= t0 + static_cast<double>(grid) * period) {
      record(t);
      while (t0 + static_cast<double>(grid) * period <= t + tolerance) ++grid;
    }
  }
  feed_sonar(t_end, true);
  if (last_recorded != t_end) record(t_end);
  result.sim_time_s = t_end - t0;
  add_estimator_events(estimators, &result);
  recorder.finish();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::vector<std::pair<std::string, std::string>> record_run_log(const Scenario& scenario, const RunResult& result,
                                                                const std::vector<ScenarioOverride>& overrides,
                                                                const std::string& run_folder) {
  std::vector<std::pair<std::string, std::string>> files;
  std::string text = "# t_s left_ticks right_ticks: every encoder sample of the run (driftlab run --record)\n";
  char line[160];
  for (const EncoderReading& r : result.encoder_readings) {
    std::snprintf(line, sizeof line, "%.17g %" PRId64 " %" PRId64 "\n", r.t_s, r.left_ticks, r.right_ticks);
    text += line;
  }
  files.emplace_back("log/encoders.csv", text);
  if (!result.sonar.empty()) {
    text = "# t_s transducer range_m max_range kind (0 uniform, 1 false positive, 2 direct, 3 multi-reflection, 4 max range)\n";
    for (const SonarRecord& r : result.sonar) {
      std::snprintf(line, sizeof line, "%.17g %d %.17g %d %d\n", r.reading.t_s, r.reading.transducer, r.reading.range_m,
                    r.reading.max_range ? 1 : 0, static_cast<int>(r.kind));
      text += line;
    }
    files.emplace_back("log/sonar.csv", text);
  }
  text = "# t_s x_m y_m theta_rad: ground truth at every encoder sample (map frame)\n";
  for (const TimedPose& p : result.encoder_truth) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g\n", p.t_s, p.pose.x_m, p.pose.y_m, p.pose.theta_rad);
    text += line;
  }
  files.emplace_back("log/truth.csv", text);

  // The config: the scenario's own keys (its --set values applied), less the simulation.
  YAML::Node source = load_yaml_file(scenario.source_file);
  apply_overrides(source, overrides, scenario.source_file);
  YAML::Node config(YAML::NodeType::Map);
  config["name"] = scenario.name;
  config["seed"] = result.seed;
  config["robot"] = relative_to(scenario.robot.source_file, run_folder);
  config["world"] = relative_to(scenario.world.source_file, run_folder);
  for (const char* key : {"start", "odometry_calibration", "record", "estimators", "expect"}) {
    if (source[key]) config[key] = source[key];
  }
  if (source["sonar"]) {
    config["sonar"] = source["sonar"];
    config["sonar"]["file"] = "log/sonar.csv";
  }
  YAML::Node odometry(YAML::NodeType::Map);
  odometry["file"] = "log/encoders.csv";
  odometry["format"] = "ticks";
  config["odometry"] = odometry;
  YAML::Node truth(YAML::NodeType::Map);
  truth["file"] = "log/truth.csv";
  truth["format"] = "plain";
  config["truth"] = truth;
  config["end_s"] = full(result.sim_time_s);
  YAML::Emitter out;
  out << config;
  files.emplace_back("replay.yaml", "# Written by driftlab run --record. `driftlab replay replay.yaml` runs this log\n"
                                    "# through the run's estimators and gives its estimates bit for bit.\n" +
                                        std::string(out.c_str()) + "\n");
  return files;
}

}  // namespace driftlab
