#include "tools/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "sim/physics_world.h"
#include "sim/robot_body.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"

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

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

int run_bench(const std::string& scenario_path, int repeats) {
  const Scenario scenario = load_scenario(scenario_path);
  RunOptions keep;
  keep.keep_wheel_setpoints = true;
  const std::vector<WheelSpeedSetpoints> setpoints = run_scenario(scenario, keep).wheel_setpoints;
  std::vector<double> runner_s, bare_s;
  for (int i = 0; i < repeats; ++i) {
    runner_s.push_back(run_scenario(scenario).wall_time_s);
    bare_s.push_back(bare_loop_seconds(scenario, setpoints));
  }
  const double runner = median(runner_s), bare = median(bare_s);
  const double steps = static_cast<double>(scenario.total_steps());
  std::printf("driftlab bench: %s, %.1f s simulated, %.0f steps of %.4f s, median of %d\n",
              scenario.name.c_str(), scenario.duration_s, steps, scenario.physics.step_s, repeats);
  std::printf("  %-28s %10s %12s %12s\n", "", "wall s", "steps/s", "x real time");
  std::printf("  %-28s %10.3f %12.0f %12.1f\n", "scenario (full runner)", runner, steps / runner,
              scenario.duration_s / runner);
  std::printf("  %-28s %10.3f %12.0f %12.1f\n", "bare Bullet loop", bare, steps / bare, scenario.duration_s / bare);
  std::printf("  runner overhead over the bare loop: %+.1f%%\n", 100.0 * (runner / bare - 1.0));
  return 0;
}

}  // namespace driftlab
