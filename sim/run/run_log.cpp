// SPDX-License-Identifier: Apache-2.0
#include "sim/run/run_log.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "sim/config/yaml_reader.h"
#include "sim/estimator_types/plugin_type.h"
#include "sim/estimator_types/process_type.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

std::string full(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string relative_to(const std::string& file, const std::string& folder) {
  return fs::absolute(file).lexically_normal().lexically_relative(fs::absolute(folder).lexically_normal()).string();
}

// The replay config's keys that come from the scenario (its --set values
// applied), less the simulation and the logs.
YAML::Node replay_config(const Scenario& scenario, const RunResult& result, const std::vector<ScenarioOverride>& overrides,
                         const std::string& run_folder) {
  YAML::Node source = scenario.source_text.empty() ? load_yaml_file(scenario.source_file)
                                                    : parse_yaml_text(scenario.source_text, scenario.source_file);
  apply_overrides(source, overrides, scenario.source_file);
  YAML::Node config(YAML::NodeType::Map);
  config["name"] = scenario.name;
  config["seed"] = result.seed;
  config["robot"] = relative_to(scenario.robot.source_file, run_folder);
  config["world"] = relative_to(scenario.world.source_file, run_folder);
  for (const char* key : {"start", "odometry_calibration", "record", "estimators", "expect"}) {
    if (source[key]) config[key] = source[key];
  }
  // An estimator's own files were relative to the scenario; the replay config lives in the run folder.
  for (const EstimatorConfig& estimator : scenario.estimators) {
    YAML::Node entry = config["estimators"][estimator.name];
    if (const auto* plugin = estimator.settings_as<PluginTypeSettings>()) {
      entry["library"] = relative_to(plugin->library, run_folder);
    } else if (const auto* process = estimator.settings_as<ProcessTypeSettings>()) {
      const std::string folder = relative_to(process->process.working_directory, run_folder);
      entry["working_directory"] = folder.empty() ? "." : folder;
    }
  }
  if (source["sonar"]) config["sonar"] = source["sonar"];
  if (source["laser"]) config["laser"] = source["laser"];
  config["end_s"] = full(result.sim_time_s);
  return config;
}

}  // namespace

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
  files.emplace_back("log/encoders.txt", text);
  if (!result.sonar.empty()) {
    text = "# t_s transducer range_m max_range kind (0 uniform, 1 false positive, 2 direct, 3 multi-reflection, 4 max range)\n";
    for (const SonarRecord& r : result.sonar) {
      std::snprintf(line, sizeof line, "%.17g %d %.17g %d %d\n", r.reading.t_s, r.reading.transducer, r.reading.range_m,
                    r.reading.max_range ? 1 : 0, static_cast<int>(r.kind));
      text += line;
    }
    files.emplace_back("log/sonar.txt", text);
  }
  if (!result.laser.empty()) {
    // What sim/logs/laser_log reads: t_s, each beam's range (%.9g keeps a
    // float bit for bit), each beam's kind.
    text = "# t_s, each beam's range_m, each beam's kind (0 hit, 1 short, 2 max range, 3 random)\n";
    char number[40];
    for (const LaserScanRecord& r : result.laser) {
      std::snprintf(number, sizeof number, "%.17g", r.scan.t_s);
      text += number;
      for (const float z : r.scan.ranges_m) {
        std::snprintf(number, sizeof number, " %.9g", static_cast<double>(z));
        text += number;
      }
      for (const LaserReturnKind kind : r.kinds) text += " " + std::to_string(static_cast<int>(kind));
      text += "\n";
    }
    files.emplace_back("log/laser.txt", text);
  }
  text = "# t_s x_m y_m theta_rad: ground truth at every encoder sample (map frame)\n";
  for (const TimedPose& p : result.encoder_truth) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g\n", p.t_s, p.pose.x_m, p.pose.y_m, p.pose.theta_rad);
    text += line;
  }
  files.emplace_back("log/truth.txt", text);

  YAML::Node config = replay_config(scenario, result, overrides, run_folder);
  if (config["sonar"]) config["sonar"]["file"] = "log/sonar.txt";
  if (config["laser"]) config["laser"]["file"] = "log/laser.txt";
  YAML::Node odometry(YAML::NodeType::Map);
  odometry["file"] = "log/encoders.txt";
  odometry["format"] = "ticks";
  config["odometry"] = odometry;
  YAML::Node truth(YAML::NodeType::Map);
  truth["file"] = "log/truth.txt";
  truth["format"] = "plain";
  config["truth"] = truth;
  YAML::Emitter out;
  out << config;
  files.emplace_back("replay.yaml", "# Written by driftlab run --record. `driftlab replay replay.yaml` runs this log\n"
                                    "# through the run's estimators and gives its estimates bit for bit.\n" +
                                        std::string(out.c_str()) + "\n");
  return files;
}

std::string bag_replay_config(const Scenario& scenario, const RunResult& result,
                              const std::vector<ScenarioOverride>& overrides, const std::string& run_folder,
                              const std::string& bag_path) {
  YAML::Node config = replay_config(scenario, result, overrides, run_folder);
  config["bag"] = relative_to(bag_path, run_folder);
  YAML::Node odometry(YAML::NodeType::Map);
  odometry["topic"] = "/joint_states";
  odometry["format"] = "ticks";
  config["odometry"] = odometry;
  if (config["sonar"]) {
    config["sonar"]["topics"].push_back("/sonar");
    config["sonar"]["kind_topic"] = "/driftlab/sonar_kind";
  }
  if (config["laser"]) {
    config["laser"]["topic"] = "/scan";
    config["laser"]["kind_topic"] = "/driftlab/laser_kind";
  }
  YAML::Node truth(YAML::NodeType::Map);
  truth["tf"]["parent"] = "map";
  truth["tf"]["child"] = "base_link";
  config["truth"] = truth;
  YAML::Emitter out;
  out << config;
  return "# Written by driftlab run --bag. `driftlab replay replay_bag.yaml` runs the bag\n"
         "# through the run's estimators and gives its estimates bit for bit.\n" +
         std::string(out.c_str()) + "\n";
}

}  // namespace driftlab
