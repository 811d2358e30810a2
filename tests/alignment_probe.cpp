// SPDX-License-Identifier: Apache-2.0
// The alignment and evo's APE and RPE of a matched pair of trajectories, for
// alignment_reference_test.py, which checks them against NumPy.
//   alignment_probe none|origin|se2|sim2 DELTA frames|metres < POSES
// POSES: a line a matched pair, "x y θ" of the truth then of the estimate.
// Prints one line of `name value` pairs (%.17g).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/ape_rpe.h"
#include "estimators/trajectory_alignment.h"

int main(int argc, char** argv) {
  using namespace driftlab;
  if (argc != 4) {
    std::fprintf(stderr, "usage: alignment_probe none|origin|se2|sim2 DELTA frames|metres < POSES\n");
    return 2;
  }
  const std::string how = argv[1], unit = argv[3];
  const TrajectoryAlignment alignment = how == "origin" ? TrajectoryAlignment::kOrigin
                                        : how == "se2"  ? TrajectoryAlignment::kSe2
                                        : how == "sim2" ? TrajectoryAlignment::kSim2
                                                        : TrajectoryAlignment::kNone;
  std::vector<Pose2> truth, estimate;
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    Pose2 t, e;
    if (in >> t.x_m >> t.y_m >> t.theta_rad >> e.x_m >> e.y_m >> e.theta_rad) truth.push_back(t), estimate.push_back(e);
  }
  const Similarity2 s = align_trajectory(truth, estimate, alignment);
  std::vector<Pose2> aligned;
  for (const Pose2& p : estimate) aligned.push_back(s.apply(p));
  const PoseErrors ape = absolute_pose_errors(truth, aligned);
  const PoseErrors rpe = relative_pose_errors(truth, aligned,
                                              rpe_pairs(truth, std::stod(argv[2]), unit == "metres" ? RpeDelta::kMetres : RpeDelta::kFrames));
  std::printf("scale %.17g rotation %.17g tx %.17g ty %.17g", s.scale, s.rotation_rad, s.translation_m.x(), s.translation_m.y());
  const auto print = [](const char* name, const std::vector<double>& errors) {
    const ErrorStatistics st = error_statistics(errors);
    std::printf(" %s_count %zu %s_rmse %.17g %s_mean %.17g %s_median %.17g %s_std %.17g %s_min %.17g %s_max %.17g %s_sse %.17g",
                name, st.count, name, st.rmse, name, st.mean, name, st.median, name, st.std, name, st.min, name, st.max, name, st.sse);
  };
  print("ape_t", ape.translation_m);
  print("ape_r", ape.rotation_rad);
  print("rpe_t", rpe.translation_m);
  print("rpe_r", rpe.rotation_rad);
  std::printf("\n");
  return 0;
}
