// SPDX-License-Identifier: Apache-2.0
// driftlab replay, fit and umbmark: the command-line side of replaying and
// calibrating from logs (sim/logs/log_replay.h, sim/logs/odometry_fit.h,
// sim/run/umbmark_runner.h). Each returns the command's exit code; bad input
// throws ConfigError for main to print.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace driftlab {

int replay_command(const std::string& config_path, std::string out_dir, bool allow_large);
// `time_offset`: "" (the config's), "auto" or seconds. `plot_file` (a PNG):
// the windows' normalized residuals against the model, drawn by `plot`
// (the plot script with these arguments).
struct FitCommand {
  double window_s = 1.0;
  bool systematic = false;
  bool robust = false;
  std::string time_offset;
  std::string out_file;
  std::string plot_file;
  std::string validate = "kfold";  // kfold, kfold:K, first-half or none
};
// Exit 1 when the model fails its held-out check (it is still printed, marked so).
int fit_command(const std::string& config_path, const FitCommand& command,
                const std::function<int(const std::vector<std::string>&)>& plot);
int umbmark_command(const std::string& scenario_path, const std::string& stops_file, double side_m, int runs,
                    double wheelbase_m);

}  // namespace driftlab
