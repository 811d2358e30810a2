// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/log_replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "sim/config/yaml_reader.h"
#include "sim/logs/log_text.h"
#include "sim/logs/laser_log.h"
#include "sim/logs/sonar_log.h"

namespace driftlab {

namespace {

// A replay's setup is read with a duration long enough for any log;
// the replay sets the real one from the log's span.
constexpr double kConfigDuration_s = 1e12;

std::string full(double value) { return shortest_text(value); }

}  // namespace

namespace {

// Where a section of a replay config reads from: its file, its bag, or the config's bag.
struct ReplaySource {
  std::string path;      // the config
  std::string root_bag;  // the config's `bag:`, if any
  std::string bag_of(YamlMap& section) const {
    if (section.has("file") && section.has("bag")) section.fail("bag", "and file both given: a log comes from one");
    if (section.has("bag")) return resolve_config_path(path, section.required_string("bag"));
    return section.has("file") ? std::string() : root_bag;
  }
};

// true: the receive stamps (the bag's), false: the messages' header stamps.
bool receive_stamps(YamlMap& section) { return choice(section, "stamps", false, {{"header", false}, {"receive", true}}); }

std::vector<std::string> names_of(YamlMap& section, const std::string& key) {
  std::vector<std::string> values;
  for (const YAML::Node& node : section.sequence(key)) {
    if (!node.IsScalar() || node.Scalar().empty()) section.fail(key, "must be a list of names");
    values.push_back(node.Scalar());
  }
  return values;
}

void read_odometry_section(YamlMap odometry, const ReplaySource& source, ReplayConfig* c) {
  c->odometry_bag = source.bag_of(odometry);
  c->odometry.format = required_choice<OdometryLogFormat>(odometry, "format",
                                       {{"ticks", OdometryLogFormat::kTicks}, {"increments", OdometryLogFormat::kIncrements},
                                        {"velocities", OdometryLogFormat::kVelocities}, {"poses", OdometryLogFormat::kPoses}});
  if (c->odometry_bag.empty()) {
    c->odometry_file = resolve_config_path(source.path, odometry.required_string("file"));
  } else {
    if (c->odometry.format == OdometryLogFormat::kPoses) {
      odometry.fail("format", "poses is a text log's: a bag's nav_msgs/Odometry gives its poses as increments");
    }
    BagOdometrySource& from = c->odometry_from_bag;
    from.topic = odometry.required_string("topic");
    from.topic_where = position_of(odometry.value("topic"), source.path);
    from.receive_stamps = receive_stamps(odometry);
    from.joints = names_of(odometry, "joints");
    if (odometry.has("joints") && from.joints.size() != 2) odometry.fail("joints", "must name two joints, the left wheel's and the right's");
    from.positions_in_ticks = choice(odometry, "units", false, {{"rad", false}, {"ticks", true}});
  }
  c->odometry.max_gap_s = odometry.number("max_gap_s", c->odometry.max_gap_s, kPositive);
  odometry.finish();
}

void read_truth_section(YamlMap& root, const ReplaySource& source, ReplayConfig* c) {
  YamlMap truth = root.map("truth");
  c->truth_bag = source.bag_of(truth);
  if (c->truth_bag.empty()) {
    c->truth_file = resolve_config_path(source.path, truth.required_string("file"));
    c->truth_format = choice(truth, "format", TruthLogFormat::kPlain,
                             {{"tum", TruthLogFormat::kTum}, {"plain", TruthLogFormat::kPlain}});
  } else {
    BagTruthSource& from = c->truth_from_bag;
    from.where = position_of(root.value("truth"), source.path);
    from.receive_stamps = receive_stamps(truth);
    if (truth.has("topic") == truth.has("tf")) truth.fail("topic", "or tf: a bag's truth comes from one topic or from a tf transform");
    if (truth.has("topic")) {
      from.topic = truth.required_string("topic");
    } else {
      YamlMap tf = truth.map("tf");
      from.tf_parent = tf.required_string("parent");
      from.tf_child = tf.required_string("child");
      if (tf.has("topics")) from.tf_topics = names_of(tf, "topics");
      tf.finish();
    }
  }
  c->truth_max_gap_s = truth.number("max_gap_s", c->truth_max_gap_s, kPositive);
  c->truth_time_offset_s = truth.number("time_offset_s", 0.0, {-kMostLogStamp_s, kMostLogStamp_s, false});
  truth.finish();
}

// Where the sonar readings come from; the rest of the section is the sonar
// model, read with the setup (SetupReading's sonar_source_keys).
void read_sonar_source(YamlMap& root, const ReplaySource& source, ReplayConfig* c) {
  YamlMap sonar = root.map("sonar");
  c->sonar_bag = source.bag_of(sonar);
  if (c->sonar_bag.empty()) {
    if (!sonar.has("file")) sonar.fail("file", "is required: the log of sonar readings (t_s transducer range_m [max_range [kind]]), or a bag");
    c->sonar_file = resolve_config_path(source.path, sonar.required_string("file"));
    return;
  }
  BagSonarSource& from = c->sonar_from_bag;
  from.where = position_of(root.value("sonar"), source.path);
  from.topics = names_of(sonar, "topics");
  from.kind_topic = sonar.string("kind_topic", "");
  from.receive_stamps = receive_stamps(sonar);
  if (sonar.has("transducers")) {
    YamlMap table = sonar.map("transducers");
    for (const std::string& frame : table.keys()) from.transducers[frame] = static_cast<int>(table.integer(frame, 0, 0, 1000));
  }
}

}  // namespace

ReplayConfig load_replay_config(const std::string& path) {
  const std::string text = read_config_text(path);  // read once: the run folder keeps what was replayed
  const YAML::Node yaml = parse_yaml_text(text, path);
  ReplayConfig c;
  YamlMap root(yaml, path, "");
  if (root.has("duration_s")) root.fail("duration_s", "is not read: a replay lasts as long as its log (end_s stops it earlier)");
  const ReplaySource source{path, root.has("bag") ? resolve_config_path(path, root.required_string("bag")) : ""};
  read_odometry_section(root.map("odometry"), source, &c);
  if (root.has("truth")) read_truth_section(root, source, &c);
  if (root.has("end_s")) {
    c.end_s = root.required_number("end_s", {-kMostLogStamp_s, kMostLogStamp_s, false});
    c.end_where = position_of(root.value("end_s"), path);
  }
  c.start_given = root.has("start");
  if (root.has("sonar")) read_sonar_source(root, source, &c);
  if (root.has("laser")) {
    YamlMap laser = root.map("laser");
    c.laser_bag = source.bag_of(laser);
    if (c.laser_bag.empty()) {
      if (!laser.has("file")) laser.fail("file", "is required: the log of laser scans (t_s, each beam's range_m [, each beam's kind]), or a bag");
      c.laser_file = resolve_config_path(path, laser.required_string("file"));
    } else {
      BagLaserSource& from = c.laser_from_bag;
      from.where = position_of(root.value("laser"), path);
      from.topic = laser.string("topic", from.topic);
      from.kind_topic = laser.string("kind_topic", "");
      from.receive_stamps = receive_stamps(laser);
    }
  }
  for (const char* key : {"commands", "repeat_commands", "kidnap", "robot_errors", "physics", "controller",
                          "encoders", "surfaces", "expect_memory"}) {
    if (root.has(key)) root.fail(key, "belongs to a simulation: a replay's robot did what its log says");
  }
  // The rest of `sonar:` and `laser:` is the sensor's model, read with the setup.
  SetupReading reading;
  reading.replay = true;
  reading.sonar_source_keys = {"file", "bag", "topics", "kind_topic", "stamps", "transducers"};
  reading.laser_source_keys = {"file", "bag", "topic", "kind_topic", "stamps"};
  c.setup = read_estimation_setup(root, reading);
  c.setup.source_text = text;
  read_snapshot_requests(root, kConfigDuration_s, &c.setup);
  root.finish();
  if (c.odometry.format == OdometryLogFormat::kTicks && !(c.setup.robot.nominal_geometry().validate().empty())) {
    root.fail("robot", "ticks need the robot's wheel geometry: " + c.setup.robot.nominal_geometry().validate());
  }
  return c;
}

double replay_log_bytes(const ReplayConfig& config) {
  double bytes = 0.0;
  for (const std::string* file : {&config.odometry_file, &config.truth_file, &config.sonar_file, &config.laser_file}) {
    std::error_code error;
    if (!file->empty()) bytes += static_cast<double>(std::filesystem::file_size(*file, error) * !error);
  }
  return bytes;
}

double replay_log_memory_bytes(const ReplayConfig& config) {
  double bytes = replay_log_bytes(config) * kReplayMemoryPerLogByte;
  std::map<std::string, std::unique_ptr<BagReader>> bags;
  const auto messages = [&](const std::string& file, const std::vector<std::string>& topics) {
    std::unique_ptr<BagReader>& reader = bags[file];
    if (!reader) reader = open_bag(file);
    std::size_t count = 0;
    for (const BagTopic& topic : reader->topics()) {
      const bool used = topics.empty() ? topic.type == "sensor_msgs/Range"
                                       : std::find(topics.begin(), topics.end(), topic.name) != topics.end();
      if (used) count += topic.messages;
    }
    return static_cast<double>(count);
  };
  if (!config.odometry_bag.empty()) bytes += kReplayMemoryPerBagMessage * messages(config.odometry_bag, {config.odometry_from_bag.topic});
  if (!config.sonar_bag.empty()) {
    std::vector<std::string> topics = config.sonar_from_bag.topics;
    bytes += kReplayMemoryPerBagMessage * messages(config.sonar_bag, topics);
  }
  if (!config.laser_bag.empty()) {
    // A scan holds a range a beam (and a kind): beams times a float's worth over a message's.
    const double beams = config.setup.robot.laser ? config.setup.robot.laser->beams : 0.0;
    bytes += (kReplayMemoryPerBagMessage + 8.0 * beams) * messages(config.laser_bag, {config.laser_from_bag.topic});
  }
  if (!config.truth_bag.empty()) {
    const BagTruthSource& from = config.truth_from_bag;
    bytes += kReplayMemoryPerBagMessage * messages(config.truth_bag, from.topic.empty() ? from.tf_topics : std::vector<std::string>{from.topic});
  }
  return bytes;
}

ReplayLogs read_replay_logs(const ReplayConfig& config, bool with_sonar) {
  ReplayLogs logs;
  std::map<std::string, std::unique_ptr<BagReader>> bags;  // each bag opened once
  const auto bag = [&](const std::string& file) -> BagReader& {
    std::unique_ptr<BagReader>& reader = bags[file];
    if (!reader) reader = open_bag(file);
    return *reader;
  };
  if (config.odometry_bag.empty()) {
    logs.odometry = read_odometry_log(config.odometry_file, config.odometry);
  } else {
    OdometryLogSettings settings = config.odometry;
    std::vector<LogRecord> records = bag_odometry_records(bag(config.odometry_bag), config.odometry_from_bag, config.setup, &settings.format);
    logs.odometry = odometry_log_from_records(std::move(records), settings, {config.odometry_bag, config.odometry_from_bag.topic});
  }
  if (with_sonar && !config.sonar_file.empty()) logs.sonar = read_sonar_log(config.sonar_file, config.setup);
  if (with_sonar && !config.laser_file.empty()) logs.laser = read_laser_log(config.laser_file, config.setup);
  if (with_sonar && !config.laser_bag.empty()) logs.laser = bag_laser_records(bag(config.laser_bag), config.laser_from_bag, config.setup);
  if (with_sonar && !config.sonar_bag.empty()) {
    const BagSonarSource& from = config.sonar_from_bag;
    logs.sonar = sonar_log_from_records(bag_sonar_records(bag(config.sonar_bag), from, config.setup), config.setup,
                                        {config.sonar_bag, from.topics.size() == 1 ? from.topics[0] : "sonar"});
  }
  TruthLog truth;
  if (!config.truth_file.empty()) truth = read_truth_log(config.truth_file, config.truth_format);
  if (!config.truth_bag.empty()) {
    const BagTruthSource& from = config.truth_from_bag;
    truth = truth_log_from_records(bag_truth_records(bag(config.truth_bag), from),
                                   {config.truth_bag, from.topic.empty() ? "tf " + from.tf_parent + " -> " + from.tf_child : from.topic});
  }
  logs.truth = std::move(truth.poses);
  logs.truth_dropped = truth.dropped;
  apply_truth_time_offset(config.truth_time_offset_s, &logs.truth);
  return logs;
}

void apply_truth_time_offset(double offset_s, Trajectory* truth) {
  if (offset_s == 0.0) return;
  for (TimedPose& pose : *truth) pose.t_s -= offset_s;
}

RunResult replay_log(const ReplayConfig& config, const RecordOptions& recording) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunResult result = replay_log(config, read_replay_logs(config), recording);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();  // the reading too
  return result;
}

// Long: the replay's loop in stamp order (odometry, sonar, laser, records,
// snapshots), the same order as the simulator's, which the hashes depend on.
RunResult replay_log(const ReplayConfig& config, ReplayLogs logs, const RecordOptions& recording) {
  const auto wall_start = std::chrono::steady_clock::now();
  const OdometryLog& odometry = logs.odometry;
  const std::vector<SonarRecord>& sonar = logs.sonar;
  const Trajectory& truth = logs.truth;
  const std::size_t truth_dropped = logs.truth_dropped;
  EstimationSetup setup = config.setup;
  const double t0 = odometry.first_t_s;
  const double t_end = config.end_s.value_or(odometry.last_t_s);
  if (!(t_end >= t0 && t_end <= odometry.last_t_s)) {
    throw ConfigError(config.end_where, "end_s (" + full(t_end) + " s) must lie within the odometry log's stamps, " + full(t0) +
                                            " to " + full(odometry.last_t_s) + " s");
  }
  setup.duration_s = t_end - t0;
  if (!config.start_given && !truth.empty()) {
    if (!interpolate_truth(truth, t0, config.truth_max_gap_s, &setup.X_map_base_start)) {
      throw ConfigError({setup.source_file, 0, 0}, "start is not given and the truth (" + full(truth.front().t_s) + " to " +
                                                          full(truth.back().t_s) + " s) does not cover the odometry's first stamp " +
                                                          full(t0) + " s: give start");
    }
  }
  EstimationSession session(setup, !truth.empty(), recording);
  for (const RunEvent& event : odometry.events) session.add_event(event.t_s, event.source, event.what);
  if (truth_dropped > 0) {
    session.add_event(t0, "log", std::to_string(truth_dropped) + " repeated or out-of-order truth stamps dropped");
  }
  if (!truth.empty() && truth.back().t_s < t_end) {
    session.add_event(truth.back().t_s, "log", "the truth ends at " + full(truth.back().t_s) + " s, " +
                                                   shortest_text(std::round((t_end - truth.back().t_s) * 1e3) / 1e3) +
                                                   " s before the odometry: nothing after it is scored");
  }

  // Snapshot times from the start of the log; taken at the first record at or after each.
  std::vector<SnapshotTime> snapshots = snapshot_times(setup.snapshots, setup.duration_s);
  const bool can_draw = !setup.world.walls.empty() || !setup.world.boxes.empty();
  if (!snapshots.empty() && !can_draw) {
    session.add_event(t0, "log", "no snapshots: the replay has no world to draw");
    snapshots.clear();
  }
  std::size_t next_snapshot = 0;

  const double period = setup.record_period_s;
  const double tolerance = 1e-6 * period;  // stamps that are grid points up to rounding
  double last_recorded = -std::numeric_limits<double>::infinity();
  const auto record = [&](double t) {
    Pose2 truth_pose;
    if (!truth.empty() && !interpolate_truth(truth, t, config.truth_max_gap_s, &truth_pose)) return;
    session.record(t, truth.empty() ? nullptr : &truth_pose);
    last_recorded = t;
    while (next_snapshot < snapshots.size() && t - t0 + tolerance >= snapshots[next_snapshot].t_s) {
      session.take_snapshot(t);
      ++next_snapshot;
    }
  };
  std::size_t next_sonar = 0;
  // Sonar readings before t (inclusive: at t too) go in before the record at t.
  // Laser scans too, merged with the sonar's by time (a sonar reading first
  // at the same stamp, as the simulator fires them).
  const std::vector<LaserScanRecord>& laser = logs.laser;
  std::size_t next_laser = 0;
  const auto due = [&](double stamp, double t, bool inclusive) { return stamp < t || (inclusive && stamp == t); };
  const auto feed_sonar = [&](double t, bool inclusive) {
    for (;;) {
      const bool sonar_due = next_sonar < sonar.size() && due(sonar[next_sonar].reading.t_s, t, inclusive);
      const bool laser_due = next_laser < laser.size() && due(laser[next_laser].scan.t_s, t, inclusive);
      if (!sonar_due && !laser_due) break;
      if (sonar_due && (!laser_due || sonar[next_sonar].reading.t_s <= laser[next_laser].scan.t_s)) {
        session.on_sonar(sonar[next_sonar++]);
      } else {
        session.on_laser_scan(laser[next_laser++]);
      }
    }
  };
  std::int64_t grid = 0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const double t = odometry.stamp(i);
    if (t > t_end) break;
    feed_sonar(t, false);
    if (odometry.format == OdometryLogFormat::kTicks) {
      session.on_encoder(odometry.ticks[i]);
    } else {
      session.on_odometry(t, odometry.increments[i].increment);
    }
    feed_sonar(t, true);
    if (t + tolerance >= t0 + static_cast<double>(grid) * period) {
      record(t);
      // The first grid point after t, found by division (a long gap would
      // take a count past it for ever) and settled by the comparison itself.
      grid = std::max(grid, static_cast<std::int64_t>(std::floor((t + tolerance - t0) / period)));
      while (t0 + static_cast<double>(grid) * period <= t + tolerance) ++grid;
      while (grid > 0 && t0 + static_cast<double>(grid - 1) * period > t + tolerance) --grid;
    }
  }
  feed_sonar(t_end, true);
  if (last_recorded != t_end) record(t_end);
  session.result().sim_time_s = t_end - t0;
  RunResult result = session.finish();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace driftlab
