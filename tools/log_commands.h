// SPDX-License-Identifier: Apache-2.0
// driftlab replay, fit and umbmark: the command-line side of replaying and
// calibrating from logs (sim/logs/log_replay.h, sim/logs/odometry_fit.h,
// sim/run/umbmark_runner.h). Each returns the command's exit code; bad input
// throws ConfigError for main to print.
#pragma once

#include <string>

namespace driftlab {

int replay_command(const std::string& config_path, std::string out_dir, bool allow_large);
int fit_command(const std::string& config_path, double window_s, bool systematic, const std::string& out_file);
int umbmark_command(const std::string& scenario_path, const std::string& stops_file, double side_m, int runs,
                    double wheelbase_m);

}  // namespace driftlab
