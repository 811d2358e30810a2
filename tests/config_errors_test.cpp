// SPDX-License-Identifier: Apache-2.0
// Bad input gets one line naming file, line, column and field, never a crash.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/config/config_error.h"
#include "sim/model/robot_description.h"
#include "sim/run/scenario.h"
#include "sim/model/world_description.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// A valid scenario whose lines the cases below replace.
std::string scenario_text(const std::string& extra = "", const std::string& world = "",
                          const std::string& robot = "") {
  return "name: probe\n"
         "world: " + (world.empty() ? source_path("worlds/room.yaml") : world) + "\n"
         "robot: " + (robot.empty() ? source_path("robots/pioneer3dx.urdf") : robot) + "\n"
         "duration_s: 5.0\n"
         "commands:\n"
         "  - {at: 1.0, move: 0.5}\n"
         "estimators:\n"
         "  dead_reckoning: {}\n" + extra;
}

struct BadInput {
  const char* name;
  const char* file;      // scenario.yaml, world.yaml or robot.urdf
  std::string text;
  std::string position;  // ":line:column:" (or ":" alone when the file cannot be read)
  std::string message;   // a substring naming the field and what was expected
  std::string scenario_extra = "";  // for a world or robot: lines the probe scenario adds
  bool names_scenario = false;      // the error is the scenario's, about its world or robot
  // Files written beside it (a map's image), and the one of them the error names, if any.
  std::vector<std::pair<std::string, std::string>> beside = {};
  std::string names_beside = "";
};

const char kGlobalMcl[] =
    "  m: {type: mcl, global: true, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\n"
    "sonar: {enabled: true}\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

std::string repeated(const std::string& text, std::size_t times) {
  std::string out;
  for (std::size_t i = 0; i < times; ++i) out += text;
  return out;
}

std::string world_text(const std::string& walls) {
  return "surfaces:\n  tile: {friction: 0.9}\nfloor:\n  surface: tile\nwalls:\n" + walls;
}

std::string urdf_with(const std::string& wheel_joint_type, const std::string& extension) {
  std::string text = driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf"));
  const std::string joint = "<joint name=\"left_wheel_joint\" type=\"continuous\">";
  text.replace(text.find(joint), joint.size(), "<joint name=\"left_wheel_joint\" type=\"" + wheel_joint_type + "\">");
  if (!extension.empty()) {
    const auto begin = text.find("  <driftlab>");
    const auto end = text.find("</driftlab>") + std::string("</driftlab>").size();
    text.replace(begin, end - begin, extension);
  }
  return text;
}

// The shipped Pioneer with one piece of its text replaced.
std::string pioneer_urdf_replacing(const std::string& from, const std::string& to) {
  std::string text = driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf"));
  text.replace(text.find(from), from.size(), to);
  return text;
}

// The shipped Pioneer with the text from `from` up to the end of `through` cut out.
std::string pioneer_urdf_cutting(const std::string& from, const std::string& through) {
  std::string text = driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf"));
  const auto begin = text.find(from);
  const auto end = text.find(through, begin) + through.size();
  text.erase(begin, end - begin);
  return text;
}

// A map_server map's YAML with one line replaced (or added), beside a valid image.
const char kSmallPgm[] = "P2\n3 2\n255\n0 254 205\n254 254 0\n";
std::string map_yaml(const std::string& from = "", const std::string& to = "") {
  std::string text = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return from.empty() ? text + to : replaced(text, from, to);
}
std::vector<std::pair<std::string, std::string>> map_image(const std::string& bytes = kSmallPgm) { return {{"m.pgm", bytes}}; }

// Long: the table of bad inputs, a row a case (its file, its text, the position and the words of the one error line).
std::vector<BadInput> bad_inputs() {
  return {
      // map_server maps as worlds.
      {"map_resolution_zero", "world.yaml", map_yaml("resolution: 0.05", "resolution: 0"), ":2:13:",
       "resolution must be > 0 and <= 10, got 0", "", false, map_image()},
      {"map_threshold_outside_unit", "world.yaml", map_yaml("occupied_thresh: 0.65", "occupied_thresh: 1.5"), ":5:18:",
       "occupied_thresh must be >= 0 and <= 1, got 1.5", "", false, map_image()},
      {"map_thresholds_in_the_wrong_order", "world.yaml", map_yaml("free_thresh: 0.196", "free_thresh: 0.7"), ":6:14:",
       "free_thresh must be below occupied_thresh (0.650000), got 0.700000", "", false, map_image()},
      {"map_unknown_mode", "world.yaml", map_yaml("", "mode: fancy\n"), ":7:7:", "mode must be 'trinary', 'scale' or 'raw', got 'fancy'",
       "", false, map_image()},
      {"map_negate_not_a_flag", "world.yaml", map_yaml("negate: 0", "negate: 2"), ":4:9:", "negate must be 0 or 1, got '2'",
       "", false, map_image()},
      {"map_image_missing", "world.yaml", map_yaml(), ":1:8:", "image 'm.pgm' (", "", false, {}},
      {"map_image_not_an_image", "world.yaml", map_yaml(), ":", "is not a map image: driftlab reads PGM and PPM",
       "", false, map_image("<html>not a map</html>\n"), "m.pgm"},
      {"map_image_size_does_not_match", "world.yaml", map_yaml(), ":",
       "PNM image: the header gives 4 x 4 pixels (16 bytes of samples), the file holds 10", "", false,
       map_image("P5\n4 4\n255\n" + std::string(10, '\xfe')), "m.pgm"},
      {"map_image_absurdly_large", "world.yaml", map_yaml(), ":", "PNM image: an image of 20000 x 20000 pixels; at most 1e8",
       "", false, map_image("P5\n20000 20000\n255\n"), "m.pgm"},
      {"map_image_broken_png", "world.yaml", map_yaml(), ":", "PNG image: a broken PNG file", "", false,
       map_image(std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16)), "m.pgm"},
      {"map_without_walls", "world.yaml", map_yaml(), ":", "the occupancy grid has no occupied cell", "", false,
       map_image("P2\n2 1\n255\n254 254\n")},
      {"world_grid_without_its_map", "world.yaml", world_text("  - {from: [0, 0], to: [1, 0]}\ngrid: {wall_height: 1}\n"),
       ":7:7:", "grid.map is required"},
      {"yaml_syntax", "scenario.yaml", "name: probe\nduration_s: [1, 2\n", ":3:1:", "YAML syntax error"},
      {"unknown_key", "scenario.yaml", scenario_text("durration: 3\n"), ":9:1:",
       "durration is not a known key (did you mean duration_s?)"},
      // A mistyped required key is reported as itself, not as the key it misses.
      {"mistyped_required_key", "scenario.yaml", scenario_text().replace(scenario_text().find("duration_s"), 10, "duraton_s"),
       ":4:1:", "duraton_s is not a known key (did you mean duration_s?); duration_s is required"},
      {"mistyped_metric", "scenario.yaml", scenario_text("expect:\n  dead_reckoning:\n    ate_rmse: {max: 1}\n"), ":11:15:",
       "expect.dead_reckoning.ate_rmse is not a metric (did you mean ate_rmse_m?"},
      {"mistyped_estimator_in_expect", "scenario.yaml", scenario_text("expect:\n  dead_reckonin:\n    ate_rmse_m: {max: 1}\n"),
       ":11:5:", "expect.dead_reckonin is not one of this scenario's estimators (nor 'goals'); did you mean dead_reckoning?"},
      {"wrong_type", "scenario.yaml", scenario_text("seed: lots\n"), ":9:7:", "seed must be an integer, got 'lots'"},
      {"negative_duration", "scenario.yaml", scenario_text().replace(scenario_text().find("5.0"), 3, "-2"), ":4:13:",
       "duration_s must be > 0 and <= 604800, got -2"},
      {"nan_parameter", "scenario.yaml", scenario_text("controller: {max_speed_m_s: .nan}\n"), ":9:29:",
       "controller.max_speed_m_s must be a finite number, got .nan"},
      {"infinite_parameter", "scenario.yaml", scenario_text("encoders: {wheel_noise_m2_per_m: .inf}\n"), ":9:34:",
       "encoders.wheel_noise_m2_per_m must be a finite number"},
      {"missing_world", "scenario.yaml", scenario_text("", "/nonexistent/world.yaml"), ":", "cannot open file"},
      {"duplicate_key", "scenario.yaml", scenario_text("seed: 1\nseed: 2\n"), ":10:1:", "seed is given twice"},
      {"missing_required", "scenario.yaml", "name: x\nworld: a\n", ":1:1:", "robot is required"},
      {"at_and_after", "scenario.yaml",
       scenario_text("").replace(scenario_text("").find("{at: 1.0, move: 0.5}"), 20, "{at: 1.0, after: previous, move: 0.5}"),
       ":6:10:", "exactly one of 'at'"},
      {"two_translations", "scenario.yaml",
       scenario_text("").replace(scenario_text("").find("{at: 1.0, move: 0.5}"), 20, "{at: 1.0, move: 0.5, speed: 0.2}"),
       ":6:21:", "commands[0].move conflicts"},
      {"unknown_estimator_type", "scenario.yaml", scenario_text("").replace(scenario_text("").find("dead_reckoning: {}"), 18, "dr: {type: kalman}"),
       ":8:14:", "estimators.dr.type must be 'dead_reckoning'"},
      // A replay's log keys are its own reader's: a scenario's sensor block refuses them.
      {"scenario_sonar_log_file", "scenario.yaml", scenario_text("sonar: {file: sonar.txt}\n"), ":9:9:",
       "sonar.file is not a known key"},
      {"expect_unknown_estimator", "scenario.yaml", scenario_text("expect:\n  mcl: {ate_rmse_m: {max: 1}}\n"), ":10:8:",
       "expect.mcl is not one of this scenario's estimators"},
      {"expect_unknown_metric", "scenario.yaml", scenario_text("expect:\n  dead_reckoning: {speed: {max: 1}}\n"), ":10:27:",
       "expect.dead_reckoning.speed is not a metric"},
      {"period_not_multiple", "scenario.yaml", scenario_text("encoders: {period_s: 0.0123}\n"), ":9:11:",
       "encoders period_s must be a whole multiple of physics.step_s"},
      {"process_without_command", "scenario.yaml", scenario_text("  mine: {type: process}\n"), ":9:9:",
       "estimators.mine.command is required: the program and its arguments"},
      {"process_command_not_words", "scenario.yaml", scenario_text("  mine: {type: process, command: [[a]]}\n"), ":9:34:",
       "estimators.mine.command must be a list of non-empty strings"},
      {"process_timeout_absurd", "scenario.yaml", scenario_text("  mine: {type: process, command: [python3], timeout_s: 1e9}\n"),
       ":9:56:", "estimators.mine.timeout_s must be >= 0.001 and <= 3600"},
      {"process_with_a_builtin_key", "scenario.yaml",
       scenario_text("  mine: {type: process, command: [python3], error_model: {}}\n"), ":9:45:",
       "estimators.mine.error_model is not a known key"},
      {"process_program_missing", "scenario.yaml", scenario_text("  mine: {type: process, command: [no_such_program]}\n"),
       ":9:34:", "estimators.mine.command 'no_such_program' is not a program on PATH"},
      // `type: python`: a module and a class by name, an interpreter that is there.
      {"python_without_module", "scenario.yaml", scenario_text("  mine: {type: python, class: F}\n"), ":9:9:",
       "estimators.mine.module is required"},
      {"python_module_not_a_name", "scenario.yaml", scenario_text("  mine: {type: python, module: my-filter, class: F}\n"),
       ":9:32:", "estimators.mine.module must be a Python module name (my_filter, labs.filters), got 'my-filter'"},
      {"python_class_not_a_name", "scenario.yaml", scenario_text("  mine: {type: python, module: f, class: a.B}\n"),
       ":9:42:", "estimators.mine.class must be a Python class name (MyFilter), got 'a.B'"},
      {"python_interpreter_missing", "scenario.yaml",
       scenario_text("  mine: {type: python, module: f, class: F, python: no_such_python}\n"), ":9:53:",
       "estimators.mine.python 'no_such_python' is not a program on PATH"},
      // The augmented Gaussian pose's prior: a scale's 1σ of 2 is no calibration; a key misspelt is named.
      {"systematic_prior_absurd", "scenario.yaml",
       scenario_text("  g: {type: gaussian, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}, "
                     "systematic_prior: {distance_scale_sigma: 2}}\n"),
       ":9:147:", "estimators.g.systematic_prior.distance_scale_sigma must be >= 0 and <= 1, got 2"},
      {"systematic_prior_misspelt", "scenario.yaml",
       scenario_text("  g: {type: gaussian, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}, "
                     "systematic_prior: {turn_sigma: 0.01}}\n"),
       ":9:125:", "estimators.g.systematic_prior.turn_sigma is not a known key"},
      {"robot_nests_too_deep", "robot.urdf",
       "<robot name=\"x\">" + repeated("<a>", 50000) + repeated("</a>", 50000) + "</robot>\n", ":1:314:",
       "elements nest deeper than 100 levels; a URDF needs a handful"},
      // Integers are read whole and bounded: none wraps into a narrower type.
      {"snapshot_width_wraps", "scenario.yaml", scenario_text("snapshot: {width: 4294967312}\n"), ":9:19:",
       "snapshot.width must be <= 8192, got 4294967312"},
      {"rays_per_cone_wraps", "scenario.yaml", scenario_text("sonar: {rays_per_cone: 4294967297}\n"), ":9:24:",
       "sonar.rays_per_cone must be <= 127, got 4294967297"},
      {"solver_iterations_wrap", "scenario.yaml", scenario_text("physics: {solver_iterations: 4294967296}\n"), ":9:30:",
       "physics.solver_iterations must be <= 10000, got 4294967296"},
      {"sample_count_absurd", "scenario.yaml",
       scenario_text("  many: {type: samples, count: 1000000000, error_model: {k_range_m2_per_m: 0, "
                     "k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\n"),
       ":9:32:", "estimators.many.count must be <= 10000000, got 1000000000"},
      {"seed_past_int64", "scenario.yaml", scenario_text("seed: 9223372036854775808\n"), ":9:7:",
       "seed must be an integer"},
      {"sweep_seed_count_absurd", "scenario.yaml",
       scenario_text("expect:\n  dead_reckoning: {ate_rmse_m: {max: 1}}\nexpect_sweep:\n  seeds: 10000000\n"
                     "  dead_reckoning: {success_rate: {min: 0.5}}\n"),
       ":12:10:", "expect_sweep.seeds must be <= 100000, got 10000000"},
      // The start: not in or against a wall or a box, not out of the world.
      {"start_in_a_box", "scenario.yaml", scenario_text("start: {x: 3.5, y: -2.5}\n"), ":9:8:",
       "start (3.500000, -2.500000) puts the robot's footprint (pioneer3dx's chassis and wheels) inside or within 1 cm "
       "of a wall or a box"},
      {"start_against_a_wall", "scenario.yaml", scenario_text("start: {x: 4.8, y: 0.0}\n"), ":9:8:",
       "start (4.800000, 0.000000) puts the robot's footprint"},
      // 0.25 m from the wall: clear of the Pioneer's half-width, not of its tail (0.2725 m behind base_link).
      {"start_backed_into_a_wall", "scenario.yaml", scenario_text("start: {x: 4.7, y: 0.0, theta: 3.14159}\n"), ":9:8:",
       "start (4.700000, 0.000000) puts the robot's footprint"},
      // Where the Pioneer starts clear (GoodInput), a robot with a chassis 0.5 m longer does not.
      {"start_clear_of_a_pioneer_not_of_a_longer_robot", "robot.urdf",
       replaced(driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf")),
                "<collision>\n      <origin xyz=\"-0.045 0 0.145\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.455",
                "<collision>\n      <origin xyz=\"-0.045 0 0.145\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.955"),
       ":9:8:", "start (4.550000, 0.000000) puts the robot's footprint", "start: {x: 4.55, y: 0.0}\n", true},
      {"start_far_away", "scenario.yaml", scenario_text("start: {x: 1e300, y: 0.0}\n"), ":9:8:",
       "lies more than 1000 m from every wall and box of the world"},
      {"plugin_without_library", "scenario.yaml", scenario_text("  mine: {type: plugin, estimator: e}\n"), ":9:9:",
       "estimators.mine.library is required"},
      {"expect_sweep_unknown_estimator", "scenario.yaml", scenario_text("expect_sweep:\n  mcl: {converged_rate: {min: 0.9}}\n"),
       ":10:8:", "expect_sweep.mcl is not one of this scenario's estimators"},
      {"expect_sweep_success_without_thresholds", "scenario.yaml",
       scenario_text("expect_sweep:\n  dead_reckoning: {success_rate: {min: 0.9}}\n"), ":10:34:",
       "needs `expect:` bounds on dead_reckoning"},
      {"expect_sweep_rate_above_one", "scenario.yaml",
       scenario_text("expect:\n  dead_reckoning: {ate_rmse_m: {max: 1}}\nexpect_sweep:\n  dead_reckoning: {success_rate: {min: 1.5}}\n"),
       ":12:40:", "expect_sweep.dead_reckoning.success_rate.min must be"},
      {"expect_sweep_nees_without_covariance", "scenario.yaml",
       scenario_text("expect_sweep:\n  dead_reckoning: {nees_consistent: true}\n"), ":10:37:",
       "needs an estimator with a covariance"},
      {"expect_sweep_unknown_statistic", "scenario.yaml",
       scenario_text("expect_sweep:\n  dead_reckoning: {ate_rmse_m: {p99: {max: 1}}}\n"), ":10:38:",
       "p99 must be mean, median, p5 or p95"},
      {"expect_sweep_one_seed", "scenario.yaml", scenario_text("expect_sweep:\n  seeds: 1\n"), ":10:10:",
       "expect_sweep.seeds must be >= 2"},
      {"empty_file", "scenario.yaml", "", ":1:1:", "expected a map of settings at the top level"},
      {"binary_junk", "scenario.yaml", std::string("\x01\xff\xfe{{[[::", 10), ":", "YAML syntax error"},
      {"negative_wall_thickness", "world.yaml", world_text("  - {from: [0, 0], to: [1, 0], thickness: -2}\n"), ":6:43:",
       "walls[0].thickness must be > 0 and <= 20000, got -2"},
      {"zero_length_wall", "world.yaml", world_text("  - {from: [1, 1], to: [1, 1]}\n"), ":6:24:",
       "walls[0].to must differ from 'from'"},
      {"unknown_surface", "world.yaml", "surfaces:\n  tile: {friction: 0.9}\nfloor:\n  surface: ice\n", ":4:12:",
       "floor.surface names surface 'ice'"},
      {"goto_unknown_artifact", "scenario.yaml",
       scenario_text("").replace(scenario_text("").find("{at: 1.0, move: 0.5}"), 20, "{at: 1.0, goto: {artifact: door_9}}"),
       ":6:32:", "goto.artifact names 'door_9', which world 'room' does not have"},
      {"artifact_unknown_kind", "world.yaml", world_text("  - {from: [0, 0], to: [1, 0]}\nartifacts:\n  - {name: w, kind: window, pose: [0, 0, 0]}\n"),
       ":8:21:", "artifacts[0].kind must be 'point', 'wall', 'corridor', 'lane', 'door' or 'junction'"},
      {"artifact_missing_width", "world.yaml", world_text("  - {from: [0, 0], to: [1, 0]}\nartifacts:\n  - {name: c, kind: corridor, pose: [0, 0, 0], length: 3}\n"),
       ":8:21:", "corridor needs a width > 0"},
      {"too_many_snapshots", "scenario.yaml", scenario_text("snapshots: [{every: 0.001}]\n"), ":9:21:",
       "snapshots[0].every would take 5001 snapshots with the entries before it; at most 1000 a run"},
      {"snapshots_added_up", "scenario.yaml",
       scenario_text("snapshots: [" + repeated("{at: 1}, ", 600) + "{every: 0.01}]\n"), ":9:",
       "snapshots[600].every would take 1101 snapshots with the entries before it; at most 1000 a run"},
      {"snapshot_entries_absurd", "scenario.yaml", scenario_text("snapshots: [" + repeated("{at: 1}, ", 1400) + "{at: 2}]\n"),
       ":9:12:", "snapshots holds 1401 entries; at most 1000 snapshots a run"},
      {"snapshot_pixels_absurd", "scenario.yaml",
       scenario_text("snapshots: [{every: 0.01}]\nsnapshot: {width: 8192, height: 8192}\n"), ":10:19:",
       "snapshot.width with 501 snapshots of 8192x8192 would render 33621 Mpx; at most 1049 Mpx a run"},
      {"duration_absurd", "scenario.yaml", replaced(scenario_text(), "duration_s: 5.0", "duration_s: 1e12"), ":4:13:",
       "duration_s must be > 0 and <= 604800"},
      {"sonar_slot_not_multiple", "scenario.yaml", scenario_text("sonar: {slot_s: 0.0123}\n"), ":9:17:",
       "sonar.slot_s must be a whole multiple of physics.step_s"},
      {"sonar_unknown_key", "scenario.yaml", scenario_text("sonar: {beam_width: 0.3}\n"), ":9:9:",
       "sonar.beam_width is not a known key"},
      {"sonar_negative_sigma", "scenario.yaml", scenario_text("sonar: {range_sigma_m: -0.01}\n"), ":9:24:",
       "sonar.range_sigma_m must be > 0 and <= 5, got -0.01"},
      {"sonar_echo_wider_than_its_range", "scenario.yaml", scenario_text("sonar: {range_sigma_m: 6}\n"), ":9:24:",
       "sonar.range_sigma_m must be > 0 and <= 5, got 6"},
      {"sonar_range_absurd", "scenario.yaml", scenario_text("sonar: {max_range_m: 1e300}\n"), ":9:22:",
       "sonar.max_range_m must be > 0 and <= 100, got 1e300"},
      {"wheel_noise_absurd", "scenario.yaml", scenario_text("encoders: {wheel_noise_m2_per_m: 1e300}\n"), ":9:34:",
       "encoders.wheel_noise_m2_per_m must be >= 0 and <= 1, got 1e300"},
      {"sonar_blind_to_its_range", "scenario.yaml", scenario_text("sonar: {min_range_m: 5.0}\n"), ":9:22:",
       "sonar.min_range_m must be below max_range_m"},
      {"mcl_without_sonar", "scenario.yaml",
       scenario_text("").replace(scenario_text("").find("dead_reckoning: {}"), 18,
                                 "m: {type: mcl, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}"),
       ":8:3:", "estimators m: an mcl estimator needs the robot's sonars"},
      {"unsafe_name", "scenario.yaml", "name: ../../etc\n", ":1:7:", "name must use letters, digits"},
      {"kidnap_after_the_end", "scenario.yaml", scenario_text("kidnap: [{at: 9.0, to: {x: 0, y: 0}}]\n"), ":9:15:",
       "kidnap[0].at must be >= 0 and <= 5, got 9.0"},
      {"kidnap_nowhere", "scenario.yaml", scenario_text("kidnap: [{at: 1.0}]\n"), ":9:10:", "kidnap[0].to is required"},
      {"kidnap_into_a_wall", "scenario.yaml", scenario_text("kidnap: [{at: 1.0, to: {x: 50, y: 0}}]\n"), ":9:",
       "kidnap[0].to must be a free place"},
      {"kidnap_out_of_order", "scenario.yaml",
       scenario_text("kidnap: [{at: 2.0, to: {x: 0, y: 0}}, {at: 1.0, to: {x: 1, y: 0}}]\n"), ":9:",
       "kidnap[1].at kidnappings must be listed in time order"},
      {"mcl_unknown_recovery", "scenario.yaml",
       scenario_text("  m: {type: mcl, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}, "
                     "recovery: {method: magic}}\nsonar: {enabled: true}\n"),
       ":9:120:", "estimators.m.recovery.method must be 'consistency_test', 'augmented_mcl' or 'none', got 'magic'"},
      {"mcl_count_and_kld_counts", "scenario.yaml",
       scenario_text("  m: {type: mcl, count: 100, min_count: 50, max_count: 200, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.count cannot be given with min_count and max_count (KLD-adaptive counts)"},
      {"mcl_max_count_below_min", "scenario.yaml",
       scenario_text("  m: {type: mcl, min_count: 500, max_count: 100, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.max_count must be at least min_count (500)"},
      {"mcl_kld_delta_too_large", "scenario.yaml",
       scenario_text("  m: {type: mcl, min_count: 10, max_count: 100, kld: {delta: 0.9}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.kld.delta must be"},
      {"mcl_unknown_estimate", "scenario.yaml",
       scenario_text("  m: {type: mcl, estimate: median, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.estimate must be 'mean' or 'heaviest_cluster', got 'median'"},
      {"mcl_unknown_normal_sampler", "scenario.yaml",
       scenario_text("  m: {type: mcl, normal_sampler: box_muller, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.normal_sampler must be 'polar' or 'table', got 'box_muller'"},
      {"mcl_absurd_threads", "scenario.yaml",
       scenario_text("  m: {type: mcl, threads: 1000, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.threads must be <= 64, got 1000"},
      {"mcl_no_false_alarms_allowed", "scenario.yaml",
       scenario_text("  m: {type: mcl, recovery: {false_alarms_per_hour: 0}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:", "estimators.m.recovery.false_alarms_per_hour must be"},
      {"mcl_negative_roughening", "scenario.yaml",
       scenario_text("  m: {type: mcl, roughening: -1, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, "
                     "k_drift_rad2_per_m: 0}}\nsonar: {enabled: true}\n"),
       ":9:30:", "estimators.m.roughening must be >= 0, got -1"},
      {"urdf_nan_mass", "robot.urdf",
       driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf")).replace(
           driftlab::testing::read_file(source_path("robots/pioneer3dx.urdf")).find("<mass value=\"8.0\"/>"), 20,
           "<mass value=\"nan\"/>"),
       ":", "link 'base_link': "},
      {"urdf_zero_length_axle", "robot.urdf",
       pioneer_urdf_replacing("<origin xyz=\"0 -0.167 0.0975\" rpy=\"0 0 0\"/>", "<origin xyz=\"0 0.167 0.0975\" rpy=\"0 0 0\"/>"),
       ":", "the left wheel must lie left (+y) of the right wheel, with an axle longer than 1 mm"},
      {"repeat_from_past_the_end", "scenario.yaml", scenario_text("repeat_commands: {from: 3}\n"), ":9:25:",
       "repeat_commands.from must name one of the 1 commands (0-based), got 3"},
      {"repeat_an_at_entry", "scenario.yaml", scenario_text("repeat_commands: {from: 0}\n"), ":6:5:",
       "commands[0] repeats (repeat_commands.from is 0), so it must be `after: previous`"},
      {"memory_bound_longer_than_the_run", "scenario.yaml",
       scenario_text("expect_memory: {every_s: 1, after_s: 10, max_growth: 0.05}\n"), ":9:",
       "expect_memory.after_s needs a run longer than after_s + every_s"},
      {"memory_bound_negative", "scenario.yaml", scenario_text("expect_memory: {after_s: 1, every_s: 1, max_growth: -0.1}\n"),
       ":9:", "expect_memory.max_growth must be >= 0, got -0.1"},
      {"urdf_without_wheels", "robot.urdf",
       pioneer_urdf_cutting("<link name=\"left_wheel\">", "<child link=\"right_wheel\"/>\n    <origin xyz=\"0 -0.167 0.0975\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>\n  </joint>"),
       ":", "driftlab.drive names joint 'left_wheel_joint', which the robot does not have"},
      {"urdf_link_its_own_parent", "robot.urdf",
       pioneer_urdf_replacing("<child link=\"sonar_7\"/>", "<child link=\"base_link\"/>"), ":",
       "joint 'sonar_7_joint': link 'base_link' cannot be its own parent"},
      {"urdf_joint_loop", "robot.urdf",
       pioneer_urdf_replacing("  <link name=\"sonar_0\"/>",
                              "  <link name=\"sonar_0\"/>\n  <link name=\"ring_a\"/>\n  <link name=\"ring_b\"/>\n"
                              "  <joint name=\"ring_ab\" type=\"fixed\"><parent link=\"ring_a\"/><child link=\"ring_b\"/></joint>\n"
                              "  <joint name=\"ring_ba\" type=\"fixed\"><parent link=\"ring_b\"/><child link=\"ring_a\"/></joint>"),
       ":", "the joints form a loop through it; they must make a tree"},
      {"urdf_sonar_outside_the_chassis", "robot.urdf",
       pioneer_urdf_replacing("<origin xyz=\"0.069 0.136 0.190\"", "<origin xyz=\"1.500 0.136 0.190\""), ":",
       "driftlab.sonar.link 'sonar_0' sits at (1.500, 0.136) m in base_link, outside the chassis"},
      // A world within 10 km of its origin; grids over it within bounds.
      {"world_wall_far_away", "world.yaml", world_text("  - {from: [0, 0], to: [1e300, 0]}\n"), ":6:",
       "walls[0].to must be >= -10000 and <= 10000, got 1e300"},
      {"world_box_of_absurd_size", "world.yaml", world_text("  - {from: [0, 4], to: [1, 4]}\nboxes:\n  - {center: [0, 0], size: [1e9, 1, 1]}\n"),
       ":8:", "boxes[0].size must be > 0 and <= 20000, got 1e9"},
      {"mcl_grid_past_its_bound", "world.yaml",
       world_text("  - {from: [-9000, -9000], to: [-8999, -9000]}\n  - {from: [9000, 9000], to: [8999, 9000]}\n"), ":9:",
       "estimators.m.type mcl: its grids over the world would hold 3.24e+10 cells of 0.1 m; at most 1e+08", kGlobalMcl, true},
      {"mcl_global_with_no_free_space", "world.yaml",
       // A corridor 0.3 m wide: every place in it, and round it, within 0.2 m of a wall.
       world_text("  - {from: [10, 10], to: [20, 10]}\n  - {from: [10, 10.3], to: [20, 10.3]}\n"), ":9:",
       "estimators.m.global needs free space to spread the samples over", kGlobalMcl, true},
      // Periods that leave the robot without a control step or an encoder sample.
      {"control_period_longer_than_the_run", "scenario.yaml", scenario_text("controller: {rate_hz: 0.1}\n"), ":9:",
       "controller rate_hz: the control period 1/rate_hz (10.000000 s) is longer than the run (duration_s 5.000000 s)"},
      {"encoder_period_longer_than_the_run", "scenario.yaml", scenario_text("encoders: {period_s: 10}\n"), ":9:",
       "encoders period_s (10.000000 s) is longer than the run (duration_s 5.000000 s): the encoders would never be read"},
      {"record_period_below_its_bound", "scenario.yaml", scenario_text("record: {period_s: 1e-9}\n"), ":9:",
       "record.period_s must be >= 0.0001 and <= 86400, got 1e-9"},
      // The laser: the URDF's bounds, the scenario's model, the filter's needs.
      {"laser_beams_past_their_bound", "robot.urdf", pioneer_urdf_replacing("beams=\"181\"", "beams=\"5000\""), ":",
       "laser.beams must be a whole number from 1 to 4096, got '5000'"},
      {"laser_rate_past_its_bound", "robot.urdf", pioneer_urdf_replacing("rate_hz=\"10\"", "rate_hz=\"1e6\""), ":",
       "laser.rate_hz must be at most 100 Hz, got '1e6'"},
      {"laser_shares_not_summing_to_one", "scenario.yaml", scenario_text("laser: {z_hit: 0.5}\n"), ":9:16:",
       "z_hit + z_short + z_max + z_rand must be 1, got 0.600000"},
      {"mcl_on_the_laser_without_it", "scenario.yaml", scenario_text("  m: {type: mcl, sensor: laser, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\n"), ":8:3:",
       "estimators m: an mcl estimator on the laser needs the robot's laser (a `laser:` block)"},
      {"mcl_laser_consistency_test_on_the_beam_model", "scenario.yaml",
       scenario_text("  m: {type: mcl, sensor: laser, laser_model: {type: beam}, recovery: {method: consistency_test}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nlaser: {enabled: true}\n"), ":9:79:",
       "estimators.m.recovery.method on the laser, consistency_test expects the likelihood field's moments"},
      {"mcl_sonar_consistency_test_with_a_laser_sensor", "scenario.yaml",
       scenario_text("  m: {type: mcl, recovery: {method: consistency_test, sensor: {sigma_hit_m: 0.01}}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\n"), ":9:",
       "estimators.m.recovery.sensor is the laser's ranges' model (sensor: laser)"},
      {"mcl_laser_consistency_test_sensor_out_of_range", "scenario.yaml",
       scenario_text("  m: {type: mcl, sensor: laser, recovery: {method: consistency_test, sensor: {sigma_hit_m: -1}}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nlaser: {enabled: true}\n"), ":9:",
       "estimators.m.recovery.sensor.sigma_hit_m"},
      {"mcl_laser_model_unknown", "scenario.yaml",
       scenario_text("  m: {type: mcl, sensor: laser, laser_model: {type: icp}, error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}}\nlaser: {enabled: true}\n"), ":9:53:",
       "estimators.m.laser_model.type must be 'likelihood_field' or 'beam', got 'icp'"},
      {"urdf_syntax", "robot.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n", ":", "XML syntax error"},
      {"urdf_no_extension", "robot.urdf", urdf_with("continuous", " "), ":", "<driftlab> extension element"},
      {"urdf_fixed_wheel", "robot.urdf", urdf_with("fixed", ""), ":", "joint 'left_wheel_joint': a drive wheel's joint must be of type continuous"},
      {"urdf_negative_torque", "robot.urdf",
       urdf_with("continuous", "<driftlab><drive left_wheel_joint=\"left_wheel_joint\" right_wheel_joint=\"right_wheel_joint\" "
                               "encoder_ticks_per_motor_rev=\"2000\" gear_ratio=\"38.3\" max_wheel_torque_nm=\"-3\" "
                               "max_wheel_speed_rad_s=\"12\"/></driftlab>"),
       ":", "drive.max_wheel_torque_nm must be a finite number > 0 and <= 1e5, got '-3'"},
      // What overflowed the model: a tick count past int64, odometry frozen, NaN truth.
      {"urdf_gear_absurd", "robot.urdf", pioneer_urdf_replacing("gear_ratio=\"38.3\"", "gear_ratio=\"1e15\""), ":",
       "drive.gear_ratio must be a finite number > 0 and <= 1e4, got '1e15'"},
      {"urdf_ticks_absurd", "robot.urdf",
       pioneer_urdf_replacing("encoder_ticks_per_motor_rev=\"2000\"", "encoder_ticks_per_motor_rev=\"1e308\""), ":",
       "drive.encoder_ticks_per_motor_rev must be a finite number > 0 and <= 1e7, got '1e308'"},
      {"urdf_ticks_per_wheel_turn_absurd", "robot.urdf",
       pioneer_urdf_replacing("encoder_ticks_per_motor_rev=\"2000\" gear_ratio=\"38.3\"",
                              "encoder_ticks_per_motor_rev=\"1e7\" gear_ratio=\"1000\""),
       ":", "ticks a wheel turn) must be at most 1e9"},
      {"urdf_wheel_huge", "robot.urdf",
       pioneer_urdf_replacing("<cylinder radius=\"0.0975\" length=\"0.047\"/></geometry>\n    </collision>",
                              "<cylinder radius=\"1e300\" length=\"0.047\"/></geometry>\n    </collision>"),
       ":", "cylinder radius and length must be > 0 and <= 100 m"},
      {"urdf_wheel_tiny", "robot.urdf",
       pioneer_urdf_replacing("<cylinder radius=\"0.0975\" length=\"0.047\"/></geometry>\n    </collision>",
                              "<cylinder radius=\"1e-5\" length=\"0.047\"/></geometry>\n    </collision>"),
       ":", "a drive wheel's radius must be at least 1 mm"},
      {"urdf_wheel_mass_absurd", "robot.urdf", pioneer_urdf_replacing("<mass value=\"0.5\"/>", "<mass value=\"1e300\"/>"), ":",
       "a wheel needs an <inertial> with mass in (0, 1e6] kg"},
      {"urdf_chassis_mass_absurd", "robot.urdf", pioneer_urdf_replacing("<mass value=\"8.0\"/>", "<mass value=\"1e300\"/>"), ":",
       "inertial mass must lie in [0, 1e6] kg"},
      {"urdf_joint_far_away", "robot.urdf",
       pioneer_urdf_replacing("<origin xyz=\"0 0.167 0.0975\"", "<origin xyz=\"0 1e300 0.0975\""), ":",
       "origin must be finite and within 100 m"},
      {"urdf_same_joint_twice", "robot.urdf",
       urdf_with("continuous", "<driftlab><drive left_wheel_joint=\"left_wheel_joint\" right_wheel_joint=\"left_wheel_joint\" "
                               "encoder_ticks_per_motor_rev=\"2000\" gear_ratio=\"38.3\" max_wheel_torque_nm=\"3\" "
                               "max_wheel_speed_rad_s=\"12\"/></driftlab>"),
       ":", "two different joints"},
  };
}

void PrintTo(const BadInput& bad, std::ostream* out) { *out << bad.name; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

// What every refusal must be: one line that begins with the file and the
// position, and says what was wrong.
void expect_one_line_naming(const ConfigError& e, const std::string& file_and_position, const std::string& what) {
  const std::string message = e.what();
  EXPECT_EQ(message.rfind(file_and_position, 0), 0u) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

TEST_P(BadInputTest, IsRejectedWithFilePositionAndField) {
  const BadInput& bad = GetParam();
  TempDir dir;
  const std::string file = dir.write(bad.file, bad.text);
  for (const auto& [name, bytes] : bad.beside) dir.write(name, bytes);
  std::string scenario_file = file;
  if (std::string(bad.file) == "world.yaml") scenario_file = dir.write("scenario.yaml", scenario_text(bad.scenario_extra, file));
  if (std::string(bad.file) == "robot.urdf") scenario_file = dir.write("scenario.yaml", scenario_text(bad.scenario_extra, "", file));
  try {
    load_scenario(scenario_file);
    FAIL() << "accepted bad input " << bad.name;
  } catch (const ConfigError& e) {
    const std::string named_file =
        std::string(bad.name) == "missing_world" ? "/nonexistent/world.yaml"
        : bad.names_scenario                    ? scenario_file
        : !bad.names_beside.empty()             ? dir.path(bad.names_beside)
                                                : file;
    expect_one_line_naming(e, named_file + bad.position, bad.message);
    if (bad.position.size() > 1) {
      EXPECT_GT(e.where().line, 0);
    }
  }
}

// Outside the table, which every test process of this file builds whole:
// 50 MB in it made each of them take seconds.
TEST(ConfigFile, OneOver10MBIsRefusedBeforeItIsRead) {
  TempDir dir;
  const std::string file = dir.write("scenario.yaml", scenario_text() + "# " + std::string(50u << 20, 'x') + "\n");
  try {
    load_scenario(file);
    FAIL() << "accepted a 50 MB scenario";
  } catch (const ConfigError& e) {
    expect_one_line_naming(e, file + ":", "is 50 MB: a config file may be at most 10 MB");
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST(SetOverride, AnAliasThatRefersToItselfOrAnAliasBombIsRefused) {
  const std::string scenario = source_path("scenarios/quickstart.yaml");
  const auto error_with = [&](const std::string& set) {
    return driftlab::testing::error_of([&] { load_scenario(scenario, {}, {driftlab::parse_override(set, "--set")}); });
  };
  EXPECT_EQ(error_with("description=&a [*a]"),
            scenario + ", --set description=&a [*a]: the value nests deeper than 64 levels (an alias that refers to itself?)");
  // Ten times as many values at each level: 10^9 at the ninth.
  std::string bomb = "description=[&l0 [x,x,x,x,x,x,x,x,x,x]";
  for (int level = 1; level < 9; ++level) {
    const std::string below = "*l" + std::to_string(level - 1);
    bomb += ", &l" + std::to_string(level) + " [" + repeated(below + ",", 9) + below + "]";
  }
  bomb += "]";
  const std::string error = error_with(bomb);
  EXPECT_NE(error.find("the value holds more than 100000 values (an alias bomb?)"), std::string::npos) << error;
  EXPECT_NE(error_with("description=" + repeated("[", 100000)).find("the value is not YAML"), std::string::npos);
}

TEST(CommandLine, ASeedBelowZeroIsRefusedNotWrapped) {
  const auto result = driftlab::testing::run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --seed -1");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "--seed -1: must be a whole number from 0 to 9223372036854775807 (2^63 - 1)\n");
  // 2^63: refused, not clamped to 2^63 - 1 as a signed read of it would be.
  const auto past = driftlab::testing::run_driftlab("run " + source_path("scenarios/quickstart.yaml") + " --seed 9223372036854775808");
  EXPECT_EQ(past.exit_code, 2);
  EXPECT_EQ(past.out, "--seed 9223372036854775808: must be a whole number from 0 to 9223372036854775807 (2^63 - 1)\n");
}

TEST(ConfigError, IsOneLineWhateverTheInputItQuotes) {
  const ConfigError quoted({"a.yaml", 3, 7}, "got 'two\nlines\tand\x01junk'");
  EXPECT_STREQ(quoted.what(), "a.yaml:3:7: got 'two\\nlines\\tand\\x01junk'");
  const ConfigError long_quote({"a.yaml", 1, 1}, "got '" + std::string(5000, 'x') + "'");
  const std::string message = long_quote.what();
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_LT(message.size(), 700u);
  EXPECT_NE(message.find("[... 4406 characters ...]"), std::string::npos) << message;
  EXPECT_EQ(message.rfind("a.yaml:1:1: got 'xxx", 0), 0u);
}

TEST(GoodInput, TheShippedScenariosWorldsAndRobotLoad) {
  EXPECT_NO_THROW(load_scenario(source_path("scenarios/quickstart.yaml")));
  EXPECT_NO_THROW(load_world(source_path("worlds/corridor.yaml")));
  EXPECT_NO_THROW(load_robot(source_path("robots/pioneer3dx.urdf")));
}

TEST(GoodInput, ThePioneerStartsWhereItsFootprintClearsTheWalls) {
  // The room's east wall's inner face is at x = 4.95; the Pioneer reaches
  // 0.1825 m ahead of base_link, 0.2725 m behind and 0.19 m to each side.
  // Its nose 2.3 cm from the wall, sideways 3.5 cm from it, and its tail
  // 6 cm from it each load; each backed 2.25 cm nearer does not
  // (start_backed_into_a_wall, start_clear_of_a_pioneer_not_of_a_longer_robot).
  TempDir dir;
  for (const char* start : {"{x: 4.745, y: 0.0}", "{x: 4.725, y: 0.0, theta: 1.5707963}", "{x: 4.6175, y: 0.0, theta: 3.14159265}",
                            "{x: 4.55, y: 0.0}"}) {
    const std::string file = dir.write("scenario.yaml", scenario_text(std::string("start: ") + start + "\n"));
    EXPECT_NO_THROW(load_scenario(file)) << start;
  }
}

}  // namespace
}  // namespace driftlab
