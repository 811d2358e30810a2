// SPDX-License-Identifier: Apache-2.0
// The reference's scenario key table (docs/reference.md) states each default; a scenario that sets
// none of those keys must load with exactly those values (to the digits the
// table gives). A default changed in the code without the table fails here.
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/run/scenario.h"
#include "sim/estimator_types/mcl_type.h"
#include "sim/estimator_types/samples_type.h"
#include "test_support.h"

namespace driftlab {
namespace {

using driftlab::testing::read_file;
using driftlab::testing::source_path;
using driftlab::testing::TempDir;

// The reference's row for a key: the line of the key table that starts with it.
std::string reference_row(const std::string& key) {
  static const std::string reference = read_file(source_path("docs/reference.md"));
  const std::string start = "\n| `" + key + "`";
  const std::size_t at = reference.find(start);
  if (at == std::string::npos) return "";
  return reference.substr(at + 1, reference.find('\n', at + 1) - at - 1);
}

// The numbers of a text, as written ("−0.05" with a minus sign too).
std::vector<std::string> numbers_in(std::string text) {
  for (std::size_t at; (at = text.find("\u2212")) != std::string::npos;) text.replace(at, 3, "-");
  static const std::regex number(R"((^|[^\w.])(-?[0-9]+(\.[0-9]+)?(e-?[0-9]+)?))");
  std::vector<std::string> found;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) {
    found.push_back((*it)[2]);
  }
  return found;
}

// True when `value` rounds to `written` at the digits written.
bool matches(const std::string& written, double value) {
  const std::size_t dot = written.find('.'), e = written.find('e');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>((e == std::string::npos ? written.size() : e) - dot - 1);
  const int exponent = e == std::string::npos ? 0 : std::stoi(written.substr(e + 1));
  return std::abs(std::stod(written) - value) <= 0.5 * std::pow(10.0, exponent - decimals) * (1 + 1e-9);
}

// A key's default from its row's default column (the `index`-th number there).
std::string column_default(const std::string& key, std::size_t index = 0) {
  const std::string row = reference_row(key);
  // | key | unit | default | meaning |
  std::vector<std::string> cells;
  for (std::size_t from = 1, bar; (bar = row.find('|', from)) != std::string::npos; from = bar + 1) {
    cells.push_back(row.substr(from, bar - from));
  }
  if (cells.size() < 3) return "";
  const std::vector<std::string> numbers = numbers_in(cells[2]);
  return index < numbers.size() ? numbers[index] : "";
}

// A sub-key's default where a row lists them in its text: "`name` (value".
std::string listed_default(const std::string& row_key, const std::string& name) {
  const std::string row = reference_row(row_key);
  const std::size_t at = row.find("`" + name + "` (");
  if (at == std::string::npos) return "";
  const std::vector<std::string> numbers = numbers_in(row.substr(at + name.size() + 4, 24));
  return numbers.empty() ? "" : numbers.front();
}

// Long: the reference's key table against the loaded defaults, a row a key.
TEST(ReferenceKeyTable, StatesTheDefaultsAScenarioLoadsWith) {
  TempDir dir;
  const std::string model = "error_model: {k_range_m2_per_m: 0, k_turn_rad2_per_rad: 0, k_drift_rad2_per_m: 0}";
  const std::string file = dir.write("defaults.yaml", "robot: " + source_path("robots/pioneer3dx.urdf") +
                                                          "\nworld: " + source_path("worlds/room.yaml") +
                                                          "\nduration_s: 10\nsonar: {}\nestimators:\n"
                                                          "  dr: {type: dead_reckoning}\n"
                                                          "  s: {type: samples, " + model + "}\n"
                                                          "  m: {type: mcl, " + model + ", recovery: {}}\n"
                                                          "  a: {type: mcl, " + model + ", recovery: {method: augmented_mcl}}\n");
  const Scenario s = load_scenario(file);
  const SampledPoseSettings& samples = s.estimators[1].settings_as<SamplesTypeSettings>()->samples;
  const MclSettings& mcl = s.estimators[2].settings_as<MclTypeSettings>()->mcl;
  const MclSettings& augmented = s.estimators[3].settings_as<MclTypeSettings>()->mcl;
  const SonarModelParameters& sonar = s.sonar.model;
  struct Row {
    std::string key, written;
    double loaded;
  };
  const std::vector<Row> rows = {
      {"seed", column_default("seed"), static_cast<double>(s.seed)},
      {"physics.step_s", column_default("physics.step_s"), s.physics.step_s},
      {"physics.solver_iterations", column_default("physics.solver_iterations"), static_cast<double>(s.physics.solver_iterations)},
      {"controller.rate_hz", column_default("controller.rate_hz"), s.controller.rate_hz},
      {"controller.max_speed_m_s", column_default("controller.max_speed_m_s"), s.controller.max_speed_m_s},
      {"controller.max_rot_speed_rad_s", column_default("controller.max_rot_speed_rad_s"), s.controller.max_rot_speed_rad_s},
      {"controller.accel_m_s2", column_default("controller.accel_m_s2"), s.controller.accel_m_s2},
      {"controller.rot_accel_rad_s2", column_default("controller.rot_accel_rad_s2"), s.controller.rot_accel_rad_s2},
      {"controller.position_tolerance_m", column_default("controller.position_tolerance_m"), s.controller.position_tolerance_m},
      {"controller.heading_tolerance_rad", column_default("controller.heading_tolerance_rad"), s.controller.heading_tolerance_rad},
      {"encoders.period_s", column_default("encoders.period_s"), s.encoder_period_s},
      {"encoders.wheel_noise_m2_per_m", column_default("encoders.wheel_noise_m2_per_m"), s.encoder_noise.wheel_noise_m2_per_m},
      {"odometry_calibration.left_wheel_scale", column_default("odometry_calibration.left_wheel_scale"), s.odometry_left_wheel_scale},
      {"odometry_calibration.right_wheel_scale", column_default("odometry_calibration.left_wheel_scale"), s.odometry_right_wheel_scale},
      {"odometry_calibration.wheel_separation_scale", column_default("odometry_calibration.left_wheel_scale"),
       s.odometry_wheel_separation_scale},
      {"robot_errors.left_wheel_radius_scale", column_default("robot_errors.left_wheel_radius_scale"), s.robot_errors.left_wheel_radius_scale},
      {"robot_errors.right_wheel_radius_scale", column_default("robot_errors.right_wheel_radius_scale"), s.robot_errors.right_wheel_radius_scale},
      {"robot_errors.wheel_separation_scale", column_default("robot_errors.wheel_separation_scale"), s.robot_errors.wheel_separation_scale},
      {"record.period_s", column_default("record.period_s"), s.record_period_s},
      {"snapshot.width", column_default("snapshot.width", 0), static_cast<double>(s.snapshot_options.width_px)},
      {"snapshot.height", column_default("snapshot.width", 1), static_cast<double>(s.snapshot_options.height_px)},
      {"snapshot.robot_view_span_m", column_default("snapshot.robot_view_span_m"), s.snapshot_options.robot_view_span_m},
      {"sonar.slot_s", listed_default("sonar", "slot_s"), s.sonar.slot_s},
      {"sonar.cone_half_angle_rad", listed_default("sonar", "cone_half_angle_rad"), s.sonar.cone_half_angle_rad},
      {"sonar.rays_per_cone", listed_default("sonar", "rays_per_cone"), static_cast<double>(s.sonar.rays_per_cone)},
      {"sonar.max_range_m", listed_default("sonar", "max_range_m"), sonar.max_range_m},
      {"sonar.min_range_m", listed_default("sonar", "min_range_m"), sonar.min_range_m},
      {"sonar.range_sigma_m", listed_default("sonar", "range_sigma_m"), sonar.range_sigma_m},
      {"sonar.false_positive_rate_per_m", listed_default("sonar", "false_positive_rate_per_m"), sonar.false_positive_rate_per_m},
      {"sonar.multi_reflection_rate_per_m", listed_default("sonar", "multi_reflection_rate_per_m"), sonar.multi_reflection_rate_per_m},
      {"sonar.beta_at_zero", listed_default("sonar", "beta_at_zero"), sonar.beta_at_zero},
      {"sonar.beta_slope_per_m", listed_default("sonar", "beta_slope_per_m"), sonar.beta_slope_per_m},
      {"sonar.reflection_limit_rad", listed_default("sonar", "reflection_limit_rad"), sonar.reflection_limit_rad},
      {"estimators.NAME.count", column_default("estimators.NAME.count"), static_cast<double>(samples.count)},
      {"estimators.NAME.update_distance_m", column_default("estimators.NAME.update_distance_m", 0), samples.update_distance_m},
      {"estimators.NAME.update_angle_rad", column_default("estimators.NAME.update_distance_m", 1), samples.update_angle_rad},
      {"estimators.NAME.sonar_model.uniform_weight", listed_default("estimators.NAME.sonar_model", "uniform_weight"),
       mcl.sonar_model.uniform_weight},
      {"estimators.NAME.resample_ess_fraction", column_default("estimators.NAME.resample_ess_fraction"), mcl.resample_ess_fraction},
      {"estimators.NAME.roughening", column_default("estimators.NAME.roughening"), mcl.roughening},
      {"estimators.NAME.clearance_m", column_default("estimators.NAME.clearance_m"), mcl.clearance_m},
      {"recovery.window_readings", listed_default("estimators.NAME.recovery", "window_readings"), mcl.recovery_test.window_readings},
      {"recovery.z", listed_default("estimators.NAME.recovery", "z"), mcl.recovery_test.z},
      {"recovery.slow_window_readings", listed_default("estimators.NAME.recovery", "slow_window_readings"),
       mcl.recovery_test.slow_window_readings},
      {"recovery.slow_z", listed_default("estimators.NAME.recovery", "slow_z"), mcl.recovery_test.slow_z},
      {"recovery.injected_share", listed_default("estimators.NAME.recovery", "injected_share"), mcl.recovery_injected_share},
      {"recovery.spread_m", listed_default("estimators.NAME.recovery", "spread_m"), mcl.recovery_spread_m},
      {"recovery.alpha_slow", listed_default("estimators.NAME.recovery", "alpha_slow"), augmented.recovery_alpha_slow},
      {"recovery.alpha_fast", listed_default("estimators.NAME.recovery", "alpha_fast"), augmented.recovery_alpha_fast},
      {"recovery.ratio_threshold", listed_default("estimators.NAME.recovery", "ratio_threshold"), augmented.recovery_ratio_threshold},
  };
  for (const Row& row : rows) {
    ASSERT_FALSE(row.written.empty()) << row.key << ": the reference's key table states no default";
    EXPECT_TRUE(matches(row.written, row.loaded)) << row.key << ": docs/reference.md says " << row.written << ", a scenario loads "
                                                 << row.loaded;
  }
  EXPECT_EQ(s.physics.solver, ConstraintSolverKind::kDantzig);  // `dantzig`
  EXPECT_TRUE(s.sonar.enabled);  // "true when the key is given"
  EXPECT_FALSE(mcl.global);
}

TEST(ReferenceKeyTable, TheCheckFailsOnADefaultThatDiffers) {
  EXPECT_TRUE(matches("0.2618", 0.2617993877991494));
  EXPECT_FALSE(matches("0.2618", 0.2619));
  EXPECT_TRUE(matches("1e-4", 1e-4));
  EXPECT_FALSE(matches("1000", 999));
  EXPECT_EQ(numbers_in("(\u22120.05), 1024, 1024"), (std::vector<std::string>{"-0.05", "1024", "1024"}));
}

}  // namespace
}  // namespace driftlab
