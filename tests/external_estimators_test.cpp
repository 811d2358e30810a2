// SPDX-License-Identifier: Apache-2.0
// Estimators driftlab did not build: plugins (a shared library's types) and
// programs over the pipe protocol. Their params are checked like any key,
// their faults end a run with one line naming them, and their runs are as
// deterministic as the built-in estimators'.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/external/checked_estimator.h"
#include "sim/external/child_process.h"
#include "sim/external/pipe_protocol.h"
#include "sim/logs/log_replay.h"
#include "sim/run/scenario.h"
#include "sim/run/scenario_runner.h"
#include "test_support.h"

namespace {

using driftlab::ConfigError;
using driftlab::EstimatorFailure;
using driftlab::RunResult;
using driftlab::Scenario;
using driftlab::testing::error_of;
using driftlab::testing::read_file;
using driftlab::testing::run_driftlab;
using driftlab::testing::source_path;
using driftlab::testing::CommandResult;
using driftlab::testing::TempDir;

// A short run in the corridor with the sonars on, and `estimators` (YAML,
// indented by two) as its only estimators.
std::string scenario_text(const std::string& estimators, double duration_s = 3.0) {
  return "name: external\n"
         "world: " + source_path("worlds/corridor.yaml") + "\n"
         "robot: " + source_path("robots/pioneer3dx.urdf") + "\n"
         "seed: 1\n"
         "duration_s: " + std::to_string(duration_s) + "\n"
         "sonar: {enabled: true}\n"
         "commands:\n"
         "  - {at: 0.5, move: 1.0}\n"
         "estimators:\n" + estimators;
}

std::string plugin_estimator(const std::string& type, const std::string& params = "{}") {
  return "  mine:\n"
         "    type: plugin\n"
         "    library: " DRIFTLAB_TEST_PLUGIN "\n"
         "    estimator: " + type + "\n"
         "    params: " + params + "\n";
}

std::string process_estimator(const std::string& mode, const std::string& extra = "") {
  return "  mine:\n"
         "    type: process\n"
         "    command: [python3, " + source_path("tests/pipe_clients/misbehaving_client.py") + ", " + mode + "]\n" +
         extra;
}

RunResult run_file(const std::string& path, std::uint64_t seed = 1) {
  return driftlab::run_scenario(driftlab::load_scenario(path, seed));
}

std::string failure_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const EstimatorFailure& e) {
    return e.what();
  }
  return "(no failure)";
}

TEST(PluginEstimator, WrappingTheBuiltInGaussianPoseGivesItsTrajectoryBitForBit) {
  // The plugin links its own copy of the estimators: the same code, the same numbers.
  const std::string model =
      "{k_range_m2_per_m: 9.59228e-07, k_turn_rad2_per_rad: 5.55744e-06, k_drift_rad2_per_m: 3.50712e-05}";
  const std::string correction = "{distance_scale: 0.99973999, turn_scale: 0.9965425, drift_rad_per_m: -0.00173271}";
  TempDir dir;
  const std::string built_in = dir.write("built_in.yaml", scenario_text("  g:\n    type: gaussian\n    error_model: " + model +
                                                                        "\n    correction: " + correction + "\n", 6.0));
  const std::string plugin = dir.write(
      "plugin.yaml", scenario_text("  g:\n    type: plugin\n    library: " DRIFTLAB_GAUSSIAN_PLUGIN
                                   "\n    estimator: gaussian\n    params: {error_model: " + model +
                                   ", correction: " + correction + "}\n", 6.0));
  const RunResult a = run_file(built_in), b = run_file(plugin);
  ASSERT_EQ(a.estimates.size(), 1u);
  ASSERT_GT(a.estimates[0].trajectory.size(), 50u);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_EQ(a.estimates[0].trajectory.back().pose.x_m, b.estimates[0].trajectory.back().pose.x_m);
  EXPECT_EQ(a.estimates[0].covariances.back(), b.estimates[0].covariances.back());
}

TEST(PluginEstimator, ItsRandomStreamIsTheSeedsAlone) {
  TempDir dir;
  const std::string path = dir.write("walk.yaml", scenario_text(plugin_estimator("random_walk", "{step_m: 0.01}")));
  const RunResult a = run_file(path, 7), b = run_file(path, 7), c = run_file(path, 8);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_NE(a.estimates[0].trajectory.back().pose.x_m, c.estimates[0].trajectory.back().pose.x_m);
  EXPECT_NE(a.estimates[0].trajectory.back().pose.x_m, 0.0);
}

TEST(PluginEstimator, ParamsAreReadWithPositionsAndUnknownOnesRefused) {
  TempDir dir;
  const auto error_for = [&](const std::string& params) {
    const std::string path = dir.write("p.yaml", scenario_text(plugin_estimator("still", params)));
    return error_of([&] { driftlab::load_scenario(path); });
  };
  const std::string file = dir.path("p.yaml");
  // `    params: {` is line 14 of scenario_text's file; its first key is at column 14.
  EXPECT_EQ(error_for("{gain: 2.0}"), file + ":14:20: estimators.mine.params.gain must be >= 0 and <= 1, got 2.0");
  EXPECT_EQ(error_for("{gian: 0.3}"), file + ":14:14: estimators.mine.params.gian is not a known key (did you mean gain?)");
  EXPECT_EQ(error_for("{mode: c}"), file + ":14:20: estimators.mine.params.mode must be 'a' or 'b', got 'c'");
  EXPECT_EQ(error_for("{count: 11}"), file + ":14:21: estimators.mine.params.count must be <= 10, got 11");
  EXPECT_EQ(error_for("{nested: {depth_m: -1}}"),
            file + ":14:32: estimators.mine.params.nested.depth_m must be >= 0 and <= 10, got -1");
  EXPECT_EQ(error_for("{nested: {deep: 1}}"), file + ":14:23: estimators.mine.params.nested.deep is not a known key");
  EXPECT_EQ(error_for("{must_be_even: 3}"), file + ":14:28: estimators.mine.params.must_be_even must be even");
  EXPECT_EQ(error_for("{gain: 0.25, mode: b, count: 4, nested: {depth_m: 2}}"), "(no error)");
}

TEST(PluginEstimator, ALibraryThatCannotServeIsRefusedAtItsKey) {
  TempDir dir;
  const auto error_for = [&](const std::string& library, const std::string& type) {
    const std::string path = dir.write(
        "l.yaml", scenario_text("  mine:\n    type: plugin\n    library: " + library + "\n    estimator: " + type + "\n"));
    return error_of([&] { driftlab::load_scenario(path); });
  };
  const std::string file = dir.path("l.yaml");
  EXPECT_EQ(error_for("missing.so", "still"),
            file + ":12:14: estimators.mine.library '" + dir.path("missing.so") + "' no such file");
  EXPECT_EQ(error_for(dir.path(), "still"), file + ":12:14: estimators.mine.library '" + dir.path() + "' is not a regular file");
  EXPECT_NE(error_for(dir.write("junk.so", "not an ELF file"), "still").find("cannot be loaded: "), std::string::npos);
  EXPECT_NE(error_for(DRIFTLAB_NO_ENTRY_PLUGIN, "still").find("is not a driftlab estimator plugin: it exports no "
                                                              "driftlab_estimator_plugin()"),
            std::string::npos);
  EXPECT_NE(error_for(DRIFTLAB_WRONG_INTERFACE_PLUGIN, "still")
                .find("was built for estimator plugin interface " + std::to_string(driftlab::kEstimatorPluginInterfaceVersion + 998) +
                      ", this driftlab has interface " + std::to_string(driftlab::kEstimatorPluginInterfaceVersion)),
            std::string::npos);
  EXPECT_EQ(error_for(DRIFTLAB_TEST_PLUGIN, "ekf"),
            file + ":13:16: estimators.mine.estimator 'ekf' is not a type the library registers (it registers "
                   "'faulty', 'nan_pose', 'needs_map', 'non_psd', 'random_walk', 'still', 'throws_on_sonar')");
}

TEST(PluginEstimator, AFactoryThatRefusesIsAConfigErrorNamingTheEstimator) {
  TempDir dir;
  const std::string text = "name: no_world\nrobot: " + source_path("robots/pioneer3dx.urdf") +
                           "\nodometry: {file: odo.txt, format: ticks}\nestimators:\n" + plugin_estimator("needs_map");
  // A replay config without a world gives a plugin no map; this one refuses to be built without.
  dir.write("odo.txt", "0 0 0\n0.01 1 1\n");
  const std::string path = dir.write("replay.yaml", text);
  const std::string error = error_of([&] { driftlab::load_replay_config(path); });
  EXPECT_NE(error.find("estimators.mine.params"), std::string::npos) << error;
  EXPECT_NE(error.find("refused by estimator 'mine' (plugin type needs_map): its factory threw: needs a map"),
            std::string::npos)
      << error;
}

TEST(PluginEstimator, ThrowingNanPosesAndBadCovariancesEndTheRunNamingTheEstimator) {
  TempDir dir;
  EXPECT_EQ(failure_of([&] { run_file(dir.write("t.yaml", scenario_text(plugin_estimator("throws_on_sonar")))); }),
            "estimator 'mine' (plugin type throws_on_sonar): on_sonar at t = 0.000 s: threw: sonar refused on purpose");
  EXPECT_EQ(failure_of([&] { run_file(dir.write("n.yaml", scenario_text(plugin_estimator("nan_pose")))); }),
            "estimator 'mine' (plugin type nan_pose): pose_map_base at t = 2.100 s: the pose (nan, 0, 0) is not finite");
  EXPECT_EQ(failure_of([&] { run_file(dir.write("c.yaml", scenario_text(plugin_estimator("non_psd")))); }),
            "estimator 'mine' (plugin type non_psd): covariance_map at t = 0.000 s: the covariance is not positive "
            "semi-definite (smallest eigenvalue -0.5)");
}

TEST(PluginEstimator, AFailedRunExitsOneAndLeavesNoRunFolder) {
  TempDir dir;
  const std::string path = dir.write("t.yaml", scenario_text(plugin_estimator("throws_on_sonar")));
  const auto result = run_driftlab("run " + path + " --out " + dir.path("run"));
  EXPECT_EQ(result.exit_code, 1) << result.out;
  EXPECT_NE(result.out.find("driftlab: estimator 'mine' (plugin type throws_on_sonar): on_sonar"), std::string::npos)
      << result.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path("run")));
}

TEST(PluginEstimator, AFailedRunIsAnErrorRowOfASweep) {
  TempDir dir;
  const std::string path = dir.write("t.yaml", scenario_text(plugin_estimator("throws_on_sonar")));
  const auto result = run_driftlab("sweep " + path + " --seeds 1..2 -j 2 --out " + dir.path("sweep"));
  EXPECT_EQ(result.exit_code, 1) << result.out;
  EXPECT_NE(result.out.find("2 errors"), std::string::npos) << result.out;
  const std::string rows = read_file(dir.path("sweep/sweep.csv"));
  EXPECT_NE(rows.find("0,0,1,error: estimator 'mine' (plugin type throws_on_sonar): on_sonar"), std::string::npos) << rows;
  EXPECT_NE(rows.find("1,0,2,error: estimator 'mine' (plugin type throws_on_sonar): on_sonar"), std::string::npos) << rows;
}

// A plugin that ends driftlab's process (exit(0), _exit(0)), crashes or
// never returns, wherever it does it (its library's loading, its factory, a
// call mid-run), fails the command with one line naming it and the call:
// never exit 0, never a run folder that passes for a result. A hang is
// stopped at the plugin's timeout_s.
TEST(PluginEstimator, AFaultThatEndsOrStopsTheProcessFailsNamingTheEstimatorAndTheCall) {
  TempDir dir;
  struct Case {
    std::string fault, in, words;
  };
  const std::vector<Case> cases = {
      {"exit", "sonar", "in on_sonar at t = 1."},          {"quick_exit", "sonar", "in on_sonar at t = 1."},
      {"exit", "encoder", "in on_encoder at t = 0."},      {"quick_exit", "factory", "in its factory"},
      {"segfault", "sonar", "in on_sonar at t = 1."},      {"abort", "encoder", "in on_encoder at t = 0."},
      {"spin", "sonar", "in on_sonar at t = 1."},          {"sleep", "factory", "in its factory"},
  };
  for (const Case& c : cases) {
    const std::string name = c.fault + "_" + c.in;
    const std::string params = "{fault: " + c.fault + ", in: " + c.in + "}";
    const std::string path = dir.write(name + ".yaml", scenario_text(plugin_estimator("faulty", params) + "    timeout_s: 1\n"));
    const CommandResult run = run_driftlab("run " + path + " --out " + dir.path(name));
    EXPECT_EQ(run.exit_code, 1) << name << ": " << run.out;
    EXPECT_NE(run.out.find("driftlab: estimator 'mine' (plugin type faulty) " + c.words), std::string::npos) << name << ": " << run.out;
    if (c.fault == "spin" || c.fault == "sleep") {
      EXPECT_NE(run.out.find("did not return within its timeout_s (1 s)"), std::string::npos) << name << ": " << run.out;
    }
    EXPECT_FALSE(std::filesystem::exists(dir.path(name))) << name;
    // In a sweep: the run is an error row naming the same, and the sweep goes on.
    if (c.in == "factory") continue;  // refused as the scenario is read, before any worker
    const CommandResult sweep = run_driftlab("sweep " + path + " --seeds 1..2 -j 2 --out " + dir.path(name + "_sweep"));
    EXPECT_EQ(sweep.exit_code, 1) << name << ": " << sweep.out;
    const std::string rows = read_file(dir.path(name + "_sweep/sweep.csv"));
    EXPECT_NE(rows.find("estimator 'mine' (plugin type faulty) " + c.words), std::string::npos) << name << ": " << rows;
  }
  // A worker that replaces one stopped mid-call starts with no call in flight: the runs after are their own.
  const CommandResult after = run_driftlab("sweep " + dir.path("spin_sonar.yaml") +
                                           " --seeds 1..3 -j 1 --grid estimators.mine.params.fault=spin,none --out " + dir.path("after"));
  EXPECT_EQ(after.exit_code, 1) << after.out;
  const std::string after_rows = read_file(dir.path("after/sweep.csv"));
  for (const char* seed : {"1", "2", "3"}) {
    EXPECT_NE(after_rows.find(std::string(",0,spin,") + seed + ",error: estimator 'mine' (plugin type faulty) in on_sonar"),
              std::string::npos)
        << after_rows;
    EXPECT_NE(after_rows.find(std::string(",1,none,") + seed + ",ok,"), std::string::npos) << after_rows;
  }
  // A library whose constructor calls exit(0) as it is loaded.
  const std::string on_load = dir.write("load.yaml", scenario_text("  mine:\n    type: plugin\n    library: " DRIFTLAB_EXIT_ON_LOAD_PLUGIN
                                                                    "\n    estimator: none\n"));
  const CommandResult loaded = run_driftlab("run " + on_load + " --out " + dir.path("load"));
  EXPECT_EQ(loaded.exit_code, 1) << loaded.out;
  EXPECT_NE(loaded.out.find("driftlab: plugin library '" DRIFTLAB_EXIT_ON_LOAD_PLUGIN "' in its loading exited (status 0)"),
            std::string::npos)
      << loaded.out;
  // --json says so too, with the exit code.
  const CommandResult json = run_driftlab("--json run " + dir.path("exit_sonar.yaml") + " --out " + dir.path("json"));
  EXPECT_EQ(json.exit_code, 1);
  EXPECT_NE(json.out.find("\"exit_code\": 1"), std::string::npos) << json.out;
}

// A process estimator's child in its own session (setsid) leaves the
// estimator's process group, so stopping the group misses it; driftlab is its
// subreaper and kills it when the run ends, in a run and in a sweep's workers.
TEST(ProcessEstimator, AChildInItsOwnSessionDoesNotOutliveTheRun) {
  TempDir dir;
  const auto alive = [](const std::string& pid_file) {
    const std::string pid = read_file(pid_file);
    std::ifstream stat("/proc/" + pid + "/stat");
    std::string text;
    std::getline(stat, text);
    // Gone, or a zombie not yet reaped by whoever inherited it.
    return !text.empty() && text.substr(text.rfind(')') + 2, 1) != "Z";
  };
  const std::string run = dir.write("run.yaml", scenario_text(process_estimator("setsid_child, " + dir.path("run.pid"))));
  const CommandResult r = run_driftlab("run " + run + " --out " + dir.path("run"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(alive(dir.path("run.pid"))) << "pid " << read_file(dir.path("run.pid"));
  const std::string sweep = dir.write("sweep.yaml", scenario_text(process_estimator("setsid_child, " + dir.path("sweep.pid"))));
  const CommandResult s = run_driftlab("sweep " + sweep + " --seeds 1..2 -j 1 --out " + dir.path("sweep"));
  EXPECT_EQ(s.exit_code, 0) << s.out;
  EXPECT_FALSE(alive(dir.path("sweep.pid"))) << "pid " << read_file(dir.path("sweep.pid"));
}

TEST(PluginEstimator, ItsDiagnosticsAreKeptInTheRunFolder) {
  TempDir dir;
  const std::string path = dir.write("s.yaml", scenario_text(plugin_estimator("still", "{mode: b}")));
  const auto result = run_driftlab("run " + path + " --out " + dir.path("run"));
  EXPECT_EQ(result.exit_code, 0) << result.out;
  EXPECT_EQ(read_file(dir.path("run/mine.log")), "still: mode b\n");
}

TEST(CheckedEstimator, ACovarianceIsUsableIffFiniteSymmetricAndPositiveSemiDefinite) {
  using driftlab::covariance_problem;
  EXPECT_EQ(covariance_problem(Eigen::Matrix3d::Zero()), "");
  const Eigen::Vector3d v(0.3, -1.0, 2.0);
  EXPECT_EQ(covariance_problem(v * v.transpose()), "");  // rank one: singular, still a covariance
  EXPECT_EQ(covariance_problem(Eigen::Vector3d(1e-6, 4e-6, 1e-4).asDiagonal()), "");
  // Every diagonal entry and 2×2 minor positive, the determinant negative.
  Eigen::Matrix3d C;
  C << 1.0, 0.9, 0.9, 0.9, 1.0, -0.9, 0.9, -0.9, 1.0;
  EXPECT_EQ(covariance_problem(C), "is not positive semi-definite (smallest eigenvalue -0.8)");
  C << 1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0;
  EXPECT_EQ(covariance_problem(C), "is not positive semi-definite (smallest eigenvalue -1)");
  C = Eigen::Matrix3d::Identity();
  C(0, 1) = 0.1;
  EXPECT_EQ(covariance_problem(C), "is not symmetric");
  C(0, 1) = std::nan("");
  EXPECT_EQ(covariance_problem(C), "is not finite");
}

TEST(ExternalEstimators, ARecordedRunReplaysToTheSameHashWithAPluginAndAProgram) {
  TempDir dir;
  // The program is named relative to the scenario's folder; the replay config lives in the run folder.
  dir.write("filters/stand_still.py", "import driftlab_estimator as dl\ndl.serve(dl.Estimator)\n");
  const std::string path = dir.write(
      "scenario/s.yaml",
      scenario_text(plugin_estimator("random_walk", "{step_m: 0.01}") +
                    "  theirs:\n    type: process\n    command: [python3, stand_still.py]\n"
                    "    working_directory: ../filters\n"));
  const auto run = run_driftlab("run " + path + " --record --out " + dir.path("run"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto replay = run_driftlab("replay " + dir.path("run/replay.yaml") + " --out " + dir.path("replay"));
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  const auto hash_of = [](const std::string& out) {
    const std::size_t at = out.find("hash ");
    return at == std::string::npos ? std::string("(none)") : out.substr(at + 5, 16);
  };
  EXPECT_NE(hash_of(run.out), "(none)") << run.out;
  EXPECT_EQ(hash_of(run.out), hash_of(replay.out)) << replay.out;
}

// The pipe protocol's messages, byte for byte.
TEST(PipeProtocol, ReadingsAreWrittenShortestRoundTrip) {
  std::string out;
  driftlab::append_encoder(7, {0.01, -3, 5}, &out);
  driftlab::append_odometry(8, 0.1, {0.25, -0.125, 0.0}, &out);
  driftlab::append_odometry(8, 0.2, {0.25, -0.125, 0.0, {4e-4, 9e-4, -0.0003}}, &out);  // a bridged gap's
  driftlab::append_sonar(9, {0.3, 4, 5.0, true}, &out);
  driftlab::append_estimate_request(10, 1.0 / 3.0, &out);
  driftlab::append_end(11, &out);
  EXPECT_EQ(out,
            "{\"type\":\"encoder\",\"seq\":7,\"t_s\":0.01,\"left_ticks\":-3,\"right_ticks\":5}\n"
            "{\"type\":\"odometry\",\"seq\":8,\"t_s\":0.1,\"delta_s_m\":0.25,\"delta_theta_rad\":-0.125,\"alpha_rad\":0}\n"
            "{\"type\":\"odometry\",\"seq\":8,\"t_s\":0.2,\"delta_s_m\":0.25,\"delta_theta_rad\":-0.125,\"alpha_rad\":0,"
            "\"added\":{\"s_m2\":4e-04,\"theta_rad2\":9e-04,\"s_theta_m_rad\":-3e-04}}\n"
            "{\"type\":\"sonar\",\"seq\":9,\"t_s\":0.3,\"transducer\":4,\"range_m\":5,\"max_range\":true}\n"
            "{\"type\":\"estimate\",\"seq\":10,\"t_s\":0.3333333333333333}\n"
            "{\"type\":\"end\",\"seq\":11}\n");
}

TEST(PipeProtocol, AnswersAreCheckedFieldByField) {
  driftlab::EstimateAnswer answer;
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":4,"pose":[1,2.5,-0.5]})", 4, &answer), "");
  EXPECT_EQ(answer.pose.y_m, 2.5);
  EXPECT_FALSE(answer.covariance);
  EXPECT_EQ(driftlab::parse_estimate_answer(
                R"({"type":"estimate","seq":4,"pose":[0,0,0],"covariance":[1,0,0,0,2,0,0,0,3]})", 4, &answer),
            "");
  EXPECT_EQ((*answer.covariance)(1, 1), 2.0);
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":5,"pose":[0,0,0]})", 4, &answer),
            "answered request 5 out of order (expected 4)");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":4,"pose":[NaN,0,0]})", 4, &answer),
            "answered a number that is not finite (NaN or Infinity)");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":4,"pose":[null,0,0]})", 4, &answer),
            "answered a pose that is not three finite numbers: [null,0,0]");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":4,"pose":[0,0]})", 4, &answer),
            "answered without a \"pose\" [x, y, theta]");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"estimate","seq":4,"pose":[0,0,0],"covariance":[1]})", 4, &answer),
            "answered a \"covariance\" that is not 9 numbers");
  EXPECT_EQ(driftlab::parse_estimate_answer("[1,2]", 4, &answer), "wrote a line that is not a JSON object: [1,2]");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"ready"})", 4, &answer),
            "answered with a \"ready\" (expected \"estimate\")");
  EXPECT_EQ(driftlab::parse_estimate_answer(R"({"type":"error","message":"lost"})", 4, &answer),
            "reported an error: lost");
}

TEST(PipeProtocol, ParamsBecomeJsonWithYamlsTypes) {
  const YAML::Node params = YAML::Load("{a: 1, b: 2.5, c: true, d: ~, e: text, f: '3', g: [1, x], h: {i: -1e-3}}");
  EXPECT_EQ(driftlab::yaml_to_json(params),
            R"({"a":1,"b":2.5,"c":true,"d":null,"e":"text","f":"3","g":[1,"x"],"h":{"i":-0.001}})");
}

TEST(ProcessEstimator, GetsEveryReadingInOrderWithTheHelloFirst) {
  TempDir dir;
  const std::string log = dir.path("messages.jsonl");
  const std::string path =
      dir.write("r.yaml", scenario_text(process_estimator("record, " + log, "    params: {gate: 3}\n")));
  const RunResult result = run_file(path);
  std::ifstream in(log);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_GT(lines.size(), 100u);
  EXPECT_EQ(lines.front().rfind("{\"estimator\":\"mine\",\"map\":{\"segments\":[[", 0), 0u) << lines.front();
  EXPECT_NE(lines.front().find("\"params\":{\"gate\":3}"), std::string::npos);
  EXPECT_NE(lines.front().find("\"protocol\":1"), std::string::npos);
  EXPECT_EQ(lines.back(), "{\"type\":\"end\",\"seq\":" + std::to_string(lines.size()) + "}");
  std::size_t encoders = 0, sonars = 0, requests = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // Every message carries its number, 1, 2, 3, ...
    EXPECT_NE(lines[i].find("\"seq\":" + std::to_string(i + 1) + (i == 0 ? "," : "")), std::string::npos) << lines[i];
    encoders += lines[i].find("\"type\":\"encoder\"") != std::string::npos;
    sonars += lines[i].find("\"type\":\"sonar\"") != std::string::npos;
    requests += lines[i].find("\"type\":\"estimate\"") != std::string::npos;
  }
  EXPECT_EQ(requests, result.records);
  EXPECT_EQ(sonars, result.sonar.size());
  EXPECT_EQ(encoders, 301u);  // 3 s at the encoders' 100 Hz, and the reading at t = 0
}

TEST(ProcessEstimator, EachWayOfGoingWrongIsOneLineNamingTheMessage) {
  TempDir dir;
  const auto failure = [&](const std::string& mode, const std::string& extra = "") {
    return failure_of([&] { run_file(dir.write(mode + ".yaml", scenario_text(process_estimator(mode, extra)))); });
  };
  const auto starts_with_label = [&](const std::string& message) {
    return message.rfind("estimator 'mine' (process python3 ", 0) == 0;
  };
  std::string m = failure("exit_at_hello");
  EXPECT_TRUE(starts_with_label(m)) << m;
  EXPECT_NE(m.find("message 1 (hello): closed its output and exited with status 3; its stderr ends: giving up on purpose"),
            std::string::npos) << m;
  m = failure("hang", "    timeout_s: 2\n");
  EXPECT_NE(m.find(" (estimate at t = 0.000 s): sent no answer within 2 s"), std::string::npos) << m;
  m = failure("malformed");
  EXPECT_NE(m.find("(estimate at t = 0.000 s): wrote a line that is not JSON: {this is not json"), std::string::npos) << m;
  m = failure("out_of_order");
  EXPECT_NE(m.find("answered request "), std::string::npos) << m;
  EXPECT_NE(m.find(" out of order (expected "), std::string::npos) << m;
  m = failure("nan");
  EXPECT_NE(m.find("answered a number that is not finite (NaN or Infinity)"), std::string::npos) << m;
}

TEST(ProcessEstimator, AStartUpSlowerThanAnAnswerIsNoHangTheHelloHasItsOwnTimeout) {
  // 2.5 s before it reads the hello, 2 s allowed an answer: the hello's own
  // 60 s covers it; limited to 2 s too, it is the hello that fails (it
  // cannot answer before 2.5 s, however idle the machine).
  TempDir dir;
  const std::string slow = dir.write("s.yaml", scenario_text(process_estimator("slow_start", "    timeout_s: 2\n")));
  EXPECT_EQ(failure_of([&] { run_file(slow); }), "(no failure)");
  const std::string strict =
      dir.write("t.yaml", scenario_text(process_estimator("slow_start", "    timeout_s: 2\n    hello_timeout_s: 2\n")));
  const std::string m = failure_of([&] { run_file(strict); });
  EXPECT_NE(m.find("message 1 (hello): sent no answer within 2 s"), std::string::npos) << m;
}

TEST(ProcessEstimator, AProgramThatHangsIsKilledAndReaped) {
  TempDir dir;
  const std::string pid_file = dir.path("pid");
  const std::string path = dir.write("p.yaml", scenario_text(process_estimator("pid, " + pid_file, "    timeout_s: 2\n")));
  const std::string m = failure_of([&] { run_file(path); });
  EXPECT_NE(m.find("sent no answer within 2 s"), std::string::npos) << m;
  // The program wrote its pid before it answered the hello, which has its own
  // 60 s (hello_timeout_s): a start-up slowed by a loaded machine is no hang.
  const pid_t pid = std::stoi(read_file(pid_file));
  EXPECT_NE(::kill(pid, 0), 0);  // gone, and not a zombie of ours either
  EXPECT_EQ(errno, ESRCH);
}

TEST(ProcessEstimator, ARefusedParameterIsAConfigErrorAtItsLine) {
  TempDir dir;
  const std::string path = dir.write("p.yaml", scenario_text(process_estimator("refuse_param", "    params:\n      gate: 3.0\n")));
  EXPECT_EQ(error_of([&] { run_file(path); }), path + ":14:13: estimators.mine.params.gate must lie in [0, 1], got 3");
  // Set by an override, the refusal names the override, whether it set the key or the map holding it.
  const std::string fine = dir.write("q.yaml", scenario_text(process_estimator("refuse_param", "    params:\n      gate: 0.5\n")));
  EXPECT_EQ(error_of([&] { driftlab::run_scenario(driftlab::load_scenario(fine)); }), "(no error)");
  for (const std::string set : {"estimators.mine.params.gate=3", "estimators.mine.params={gate: 3}"}) {
    EXPECT_EQ(error_of([&] { driftlab::run_scenario(driftlab::load_scenario(fine, {}, {driftlab::parse_override(set, "--set")})); }),
              fine + ", --set " + set + ": estimators.mine.params.gate must lie in [0, 1], got 3");
  }
}

TEST(ProcessEstimator, AProgramThatCannotStartIsRefusedWithTheConfig) {
  TempDir dir;
  const std::string path = dir.write("p.yaml", scenario_text("  mine:\n    type: process\n    command: [./no_such_program]\n"));
  EXPECT_EQ(error_of([&] { driftlab::load_scenario(path); }),
            path + ":12:14: estimators.mine.command './no_such_program' is not an executable file: " +
                dir.path("no_such_program"));
  const std::string on_path =
      dir.write("q.yaml", scenario_text("  mine:\n    type: process\n    command: [no_such_program_anywhere]\n"));
  EXPECT_EQ(error_of([&] { driftlab::load_scenario(on_path); }),
            on_path + ":12:14: estimators.mine.command 'no_such_program_anywhere' is not a program on PATH");
  // Removed between the config's reading and the start, it is still named.
  try {
    driftlab::ChildProcess child({{dir.path("gone")}, "", {}});
    ADD_FAILURE() << "started a program that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot start '" + dir.path("gone") + "': No such file or directory");
  }
}

TEST(ProcessEstimator, AFailedRunKeepsTheProgramsWholeStderrBesideItsFolder) {
  // A Python estimator that raises: the error line quotes the traceback's
  // last line; DIR.failed keeps all of it, with error.json saying status
  // error, and no run folder passes for a result. Again, it replaces its own.
  TempDir dir;
  const std::string path = dir.write("t.yaml", scenario_text(process_estimator("traceback")));
  for (int i = 0; i < 2; ++i) {
    const auto result = run_driftlab("run " + path + " --out " + dir.path("run"));
    EXPECT_EQ(result.exit_code, 1) << result.out;
    EXPECT_EQ(std::count(result.out.begin(), result.out.end(), '\n'), 1) << result.out;
    EXPECT_NE(result.out.find("its stderr ends: ValueError: the filter diverged on purpose"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("its whole log: " + dir.path("run.failed") + "/mine.log"), std::string::npos) << result.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path("run")));
  const std::string log = read_file(dir.path("run.failed/mine.log"));
  EXPECT_EQ(log.rfind("Traceback (most recent call last):", 0), 0u) << log;
  EXPECT_GE(std::count(log.begin(), log.end(), '\n'), 10) << log;  // 24 lines from Python 3.11, which folds the recursion
  EXPECT_NE(log.find("in deeper"), std::string::npos);
  EXPECT_NE(log.find("ValueError: the filter diverged on purpose\n"), std::string::npos);
  const std::string error = read_file(dir.path("run.failed/error.json"));
  EXPECT_NE(error.find("\"status\": \"error\""), std::string::npos) << error;
  EXPECT_NE(error.find("\"estimator\": \"mine\""), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(dir.path("run.failed/metrics.json")));
  // A folder of the user's of that name is not replaced: the failure is still the line.
  std::filesystem::remove_all(dir.path("run.failed"));
  dir.write("run.failed/notes.txt", "mine\n");
  const auto kept = run_driftlab("run " + path + " --out " + dir.path("run"));
  EXPECT_EQ(kept.exit_code, 1) << kept.out;
  EXPECT_NE(kept.out.find("its log could not be kept"), std::string::npos) << kept.out;
  EXPECT_EQ(read_file(dir.path("run.failed/notes.txt")), "mine\n");
}

TEST(ProcessEstimator, ItsStderrIsKeptInTheRunFolder) {
  TempDir dir;
  const std::string path = dir.write("s.yaml", scenario_text(process_estimator("stderr")));
  const auto result = run_driftlab("run " + path + " --out " + dir.path("run"));
  EXPECT_EQ(result.exit_code, 0) << result.out;
  EXPECT_EQ(read_file(dir.path("run/mine.log")), "hello from stderr\n");
}

}  // namespace
