// SPDX-License-Identifier: Apache-2.0
#include "tools/external_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sim/config/install_layout.h"
#include "sim/config/json_text.h"
#include "sim/estimator_types/gaussian_type.h"
#include "sim/estimator_types/mcl_type.h"
#include "sim/estimator_types/plugin_type.h"
#include "sim/estimator_types/process_type.h"
#include "sim/external/pipe_protocol.h"
#include "sim/external/process_estimator.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "sim/session/estimator_factory.h"
#include "tools/bench.h"

namespace driftlab {

namespace {

// A helper installed next to the command line (PREFIX/lib/driftlab/plugins/NAME or
// PREFIX/libexec/driftlab/NAME), else the one in this build tree.
std::string installed_or_built(InstallFolder folder, const std::string& name, const char* built) {
  const std::string installed = installed_file(folder, name);
  return installed.empty() ? std::string(built) : installed;
}

YAML::Node error_model_yaml(const OdometryErrorModel& m) {
  YAML::Node node(YAML::NodeType::Map);
  node["k_range_m2_per_m"] = m.k_range_m2_per_m;
  node["k_turn_rad2_per_rad"] = m.k_turn_rad2_per_rad;
  node["k_drift_rad2_per_m"] = m.k_drift_rad2_per_m;
  return node;
}

YAML::Node correction_yaml(const OdometryCorrection& c) {
  YAML::Node node(YAML::NodeType::Map);
  node["distance_scale"] = c.distance_scale;
  node["turn_scale"] = c.turn_scale;
  node["drift_rad_per_m"] = c.drift_rad_per_m;
  return node;
}

// A scenario's Gaussian estimator as the same model in the Gaussian-pose plugin.
EstimatorConfig as_plugin(const EstimatorConfig& gaussian) {
  const GaussianTypeSettings& belief = *gaussian.settings_as<GaussianTypeSettings>();
  PluginTypeSettings settings;
  settings.library = installed_or_built(InstallFolder::kLib, "plugins/libdriftlab_gaussian_plugin.so", DRIFTLAB_GAUSSIAN_PLUGIN);
  settings.type = "gaussian";
  settings.params.node["error_model"] = error_model_yaml(belief.error_model);
  settings.params.node["correction"] = correction_yaml(belief.correction);
  settings.params.file = "(bench)";
  settings.params.field = "params";
  EstimatorConfig plugin;
  plugin.name = gaussian.name;
  plugin.type = &plugin_estimator_type();
  plugin.settings = settings;
  return plugin;
}

// Nanoseconds a reading for the setup's one estimator over `readings`, with a
// record (pose and covariance) every tenth, as quickstart's 100 Hz encoders
// and 10 Hz records have it.
double nanoseconds_per_reading(const EstimationSetup& setup, const std::vector<EncoderReading>& readings) {
  std::vector<std::unique_ptr<PoseEstimator>> estimators = make_estimators(setup);
  PoseEstimator& estimator = *estimators.front();
  double sink = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < readings.size(); ++i) {
    estimator.on_encoder(readings[i]);
    if (i % 10 == 0) sink += estimator.pose_map_base().x_m + (*estimator.covariance_map())(0, 0);
  }
  const double seconds = seconds_since(start);
  return sink == 12345.678 ? 0.0 : 1e9 * seconds / static_cast<double>(readings.size());
}

void print_plugin_overhead(int repeats) {
  Scenario scenario = load_scenario(shipped_file("scenarios/quickstart.yaml"));
  scenario.snapshots.clear();
  scenario.expectations.clear();
  const auto gaussian = std::find_if(scenario.estimators.begin(), scenario.estimators.end(),
                                     [](const EstimatorConfig& c) { return c.type == &gaussian_estimator_type(); });
  if (gaussian == scenario.estimators.end()) return;
  Scenario built_in = scenario, plugin = scenario;
  built_in.estimators = {*gaussian};
  plugin.estimators = {as_plugin(*gaussian)};
  RunOptions keep;
  keep.keep_encoder_readings = true;
  const RunResult a = run_scenario(built_in, keep);
  const RunResult b = run_scenario(plugin);
  std::vector<double> run_a, run_b, alone_a, alone_b;
  // Alternating, and more often than the rest: the two differ by less than
  // a run's own spread.
  const int pairs = 2 * repeats + 1;
  for (int i = 0; i < pairs; ++i) {
    run_a.push_back(run_scenario(built_in).wall_time_s);
    run_b.push_back(run_scenario(plugin).wall_time_s);
    alone_a.push_back(nanoseconds_per_reading(built_in, a.encoder_readings));
    alone_b.push_back(nanoseconds_per_reading(plugin, a.encoder_readings));
  }
  std::printf("  Gaussian pose as a plugin, quickstart (%zu encoder readings), median of %d:\n"
              "    whole run, built-in %.3f s, plugin %.3f s: %+.1f%%; estimator alone, built-in %.0f ns, plugin %.0f ns"
              " a reading: %+.1f%%; same trajectory: %s\n",
              a.encoder_readings.size(), pairs, median(run_a), median(run_b),
              100.0 * (median(run_b) / median(run_a) - 1.0), median(alone_a), median(alone_b),
              100.0 * (median(alone_b) / median(alone_a) - 1.0),
              a.estimates[0].trajectory.back().pose.x_m == b.estimates[0].trajectory.back().pose.x_m &&
                      a.estimates[0].covariances.back() == b.estimates[0].covariances.back()
                  ? "yes, bit for bit"
                  : "NO");
}

// Readings a second through the pipe protocol to `command`, an estimate
// request after every tenth.
double pipe_readings_per_second(const EstimationSetup& setup, const std::vector<std::string>& command,
                                std::size_t readings) {
  ProcessEstimatorSettings settings;
  settings.command = command;
  settings.timeout_s = 30.0;
  settings.environment = {{"PYTHONPATH", python_client_directory()}};
  const YamlMap params(YAML::Node(YAML::NodeType::Map), "(bench)", "params");
  ProcessEstimator estimator(estimator_context(setup, "pipe", nullptr), settings, params);
  const auto start = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (std::size_t i = 0; i < readings; ++i) {
    const auto ticks = static_cast<std::int64_t>(i) * 37;
    estimator.on_encoder({0.01 * static_cast<double>(i), ticks, ticks + 5});
    if (i % 10 == 9) sink += estimator.pose_map_base().x_m;
  }
  estimator.diagnostics();  // the end, and the program's exit
  const double seconds = seconds_since(start);
  return sink == 12345.678 ? 0.0 : static_cast<double>(readings) / seconds;
}

void print_python_module(int repeats, double pipe_python_readings_per_second);

void print_pipe_throughput(int repeats) {
  const Scenario scenario = load_scenario(shipped_file("scenarios/quickstart.yaml"));
  // The messages' sizes, for a reading of a 10-minute run's magnitudes.
  std::string encoder, request, answer = "{\"type\":\"estimate\",\"seq\":123457,\"pose\":[1.2345678901234567,-0.1234567890123456,0.5]}\n";
  append_encoder(123456, {612.34, 4567890, 4568012}, &encoder);
  append_estimate_request(123457, 612.34, &request);
  const std::string null_client =
      installed_or_built(InstallFolder::kLibexec, "driftlab_pipe_null_client", DRIFTLAB_PIPE_NULL_CLIENT);
  std::vector<double> cpp, python;
  for (int i = 0; i < std::min(repeats, 3); ++i) {
    cpp.push_back(pipe_readings_per_second(scenario, {null_client}, 1'000'000));
    python.push_back(pipe_readings_per_second(
        scenario, {"python3", python_client_directory() + "/driftlab_estimator.py"}, 200'000));
  }
  std::printf("  pipe protocol, an estimate request after every 10th reading (reading %zu bytes, request %zu,"
              " answer ~%zu):\n"
              "    %.0f readings a second to a minimal C++ client, %.0f to the Python client module"
              " (a do-nothing estimator), median of %zu\n",
              encoder.size(), request.size(), answer.size(), median(cpp), median(python), cpp.size());
  print_python_module(repeats, median(python));
}

// The Python module's figures (driftlab/_bench.py), beside the pipe's: the
// same do-nothing workload in-process, and quickstart run from Python.
void print_python_module(int repeats, double pipe_python_readings_per_second) {
  const std::string folder = python_client_directory();
  if (!std::filesystem::exists(folder + "/driftlab/__init__.py")) {
    std::printf("  Python module: not built here (DRIFTLAB_BUILD_PYTHON=OFF, or not installed beside this driftlab)\n");
    return;
  }
  // Debian's python3, the one the module is built for, before another on the PATH.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command =
      "PYTHONPATH='" + folder + "' " + python + " -m driftlab._bench " + std::to_string(std::min(repeats, 3));
  std::string text;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
    if (::pclose(pipe) != 0) text.clear();
  }
  if (text.empty()) throw std::runtime_error("bench: `" + command + "` failed");
  const JsonValue figures = JsonValue::parse(text);
  const double rate = figures.at("in_process_readings_per_second").get<double>();
  const double call_s = figures.at("run_call_s").get<double>(), own_s = figures.at("run_own_s").get<double>();
  std::printf("  Python module, in-process: %.0f readings a second to a do-nothing Python estimator (%.1fx the pipe's"
              " to the Python client); quickstart from Python %.3f s a call, the run's own time %.3f s (+%.1f%%),"
              " median of %d\n",
              rate, rate / pipe_python_readings_per_second, call_s, own_s, 100.0 * (call_s / own_s - 1.0),
              figures.at("repeats").get<int>());
}

void print_python_office_global() {
  const std::string example = shipped_file("examples/python_ekf");
  Scenario scenario = load_scenario(shipped_file("scenarios/office_global.yaml"));
  const auto mcl = std::find_if(scenario.estimators.begin(), scenario.estimators.end(),
                                [](const EstimatorConfig& c) { return c.type == &mcl_estimator_type(); });
  if (mcl == scenario.estimators.end() || !std::filesystem::exists(example + "/sonar_ekf.py")) return;
  const MclTypeSettings& belief = *mcl->settings_as<MclTypeSettings>();
  ProcessTypeSettings settings;
  settings.process.command = {"python3", "sonar_ekf.py"};
  settings.process.working_directory = example;
  settings.params.node["error_model"] = error_model_yaml(belief.error_model);
  settings.params.node["correction"] = correction_yaml(belief.correction);
  settings.params.file = "(bench)";
  settings.params.field = "params";
  EstimatorConfig ekf;
  ekf.name = "python_ekf";
  ekf.type = &process_estimator_type();
  ekf.settings = settings;
  scenario.estimators = {ekf};
  scenario.expectations.clear();
  scenario.sweep_expectations.clear();
  scenario.snapshots.clear();
  const RunResult result = run_scenario(scenario);
  std::printf("  office_global with the Python EKF example (examples/python_ekf, its default settings, started at the"
              " true pose): %.1fx real time, ATE %.3f m\n",
              result.real_time_factor(), result.estimates[0].metrics.ate_rmse_m);
}

}  // namespace

void print_external_estimator_bench(int repeats) {
  print_plugin_overhead(repeats);
  print_pipe_throughput(repeats);
  print_python_office_global();
}

}  // namespace driftlab
