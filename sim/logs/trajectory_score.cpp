// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/trajectory_score.h"

#include <cmath>
#include <stdexcept>

#include "estimators/trajectory_association.h"
#include "sim/config/config_error.h"
#include "sim/external/checked_estimator.h"
#include "sim/logs/log_text.h"
#include "sim/logs/truth_log.h"

namespace driftlab {

namespace {

std::string span_text(const TrajectoryFile& file) {
  return shortest_text(file.poses.front().t_s) + " to " + shortest_text(file.poses.back().t_s) + " s";
}

// The matched pairs (truth, estimate), each estimate's index kept for its covariance.
struct Matched {
  Trajectory truth, estimate;
  std::vector<std::size_t> estimate_index;
};

Matched match(const TrajectoryFile& truth, const TrajectoryFile& estimate, const ScoreSettings& settings) {
  Matched out;
  if (truth.stamped != estimate.stamped) {
    throw ConfigError({estimate.path, 0, 0}, std::string("has ") + (estimate.stamped ? "" : "no ") + "stamps and the truth (" +
                                                 truth.path + ") " + (truth.stamped ? "has" : "has none") +
                                                 ": KITTI files are matched pose by pose, with each other only");
  }
  if (!estimate.stamped) {
    // KITTI: the i-th pose with the i-th, as evo does; both must be as long.
    if (truth.poses.size() != estimate.poses.size()) {
      throw ConfigError({estimate.path, 0, 0}, "holds " + std::to_string(estimate.poses.size()) + " poses and the truth " +
                                                   std::to_string(truth.poses.size()) + ": unstamped (KITTI) trajectories are matched pose by pose");
    }
    out.truth = truth.poses, out.estimate = estimate.poses;
    for (std::size_t i = 0; i < estimate.poses.size(); ++i) out.estimate_index.push_back(i);
    return out;
  }
  if (settings.interpolate) {
    for (std::size_t i = 0; i < estimate.poses.size(); ++i) {
      const double t = estimate.poses[i].t_s + settings.offset_s;
      Pose2 at;
      if (!interpolate_truth(truth.poses, t, settings.truth_max_gap_s, &at)) continue;
      out.truth.push_back({t, at});
      out.estimate.push_back({t, estimate.poses[i].pose});
      out.estimate_index.push_back(i);
    }
    return out;
  }
  std::vector<double> truth_s, estimate_s;
  for (const TimedPose& p : truth.poses) truth_s.push_back(p.t_s);
  for (const TimedPose& p : estimate.poses) estimate_s.push_back(p.t_s);
  const StampMatches m = match_nearest_stamps(truth_s, estimate_s, settings.max_difference_s, settings.offset_s);
  // The pairs' stamps from the side each of whose poses is matched once (the
  // shorter's), so that they increase: driftlab's metrics pair records by time.
  const bool by_estimate = truth_s.size() >= estimate_s.size();
  for (std::size_t k = 0; k < m.truth.size(); ++k) {
    const double t = by_estimate ? estimate_s[m.estimate[k]] + settings.offset_s : truth_s[m.truth[k]];
    out.truth.push_back({t, truth.poses[m.truth[k]].pose});
    out.estimate.push_back({t, estimate.poses[m.estimate[k]].pose});
    out.estimate_index.push_back(m.estimate[k]);
  }
  return out;
}

std::vector<Pose2> poses_of(const Trajectory& trajectory) {
  std::vector<Pose2> poses;
  for (const TimedPose& p : trajectory) poses.push_back(p.pose);
  return poses;
}

}  // namespace

TrajectoryScore score_trajectory(const TrajectoryFile& truth, const TrajectoryFile& estimate, const ScoreSettings& given) {
  TrajectoryScore score;
  score.name = estimate.name;
  score.tilted = estimate.tilted;
  ScoreSettings settings = given;
  if (settings.offset_search_s > 0.0) {
    if (!estimate.stamped || !truth.stamped) {
      throw ConfigError({estimate.path, 0, 0}, "has no stamps (or the truth has none): no time offset can be estimated");
    }
    try {
      score.offset_estimate = estimate_time_offset(truth.poses, estimate.poses, settings.offset_search_s, settings.alignment);
    } catch (const std::invalid_argument& e) {
      throw ConfigError({estimate.path, 0, 0}, std::string("time offset against the truth (") + truth.path + "): " + e.what());
    }
    settings.offset_s = score.offset_estimate->offset_s;
  }
  score.offset_s = settings.offset_s;
  Matched m = match(truth, estimate, settings);
  score.matched = m.estimate.size();
  score.unmatched = estimate.poses.size() - score.matched;
  if (score.matched < 2) {
    throw ConfigError({estimate.path, 0, 0},
                      std::to_string(score.matched) + " of its " + std::to_string(estimate.poses.size()) + " poses match a true one (" +
                          (settings.interpolate ? "the truth interpolated, across gaps up to " + shortest_text(settings.truth_max_gap_s) + " s"
                                                : "stamps within " + shortest_text(settings.max_difference_s) + " s") +
                          (settings.offset_s != 0.0 ? ", offset " + shortest_text(settings.offset_s) + " s" : "") + "); it spans " +
                          span_text(estimate) + ", the truth (" + truth.path + ") " + span_text(truth) + "; two at least are needed");
  }
  const std::vector<Pose2> truth_poses = poses_of(m.truth), estimate_poses = poses_of(m.estimate);
  score.alignment = align_trajectory(truth_poses, estimate_poses, settings.alignment);
  std::vector<Pose2> aligned;
  for (TimedPose& p : m.estimate) {
    p.pose = score.alignment.apply(p.pose);
    aligned.push_back(p.pose);
  }
  const PoseErrors ape = absolute_pose_errors(truth_poses, aligned);
  const PoseErrors rpe = relative_pose_errors(truth_poses, aligned, rpe_pairs(truth_poses, settings.rpe_delta, settings.rpe_unit));
  score.ape_translation_m = error_statistics(ape.translation_m);
  score.ape_rotation_rad = error_statistics(ape.rotation_rad);
  score.rpe_translation_m = error_statistics(rpe.translation_m);
  score.rpe_rotation_rad = error_statistics(rpe.rotation_rad);
  // Every matched pose's covariance, each scored: one that is no covariance
  // is degenerate (NEES +∞, outside the ellipse, counted), never dropped.
  std::vector<Eigen::Matrix3d> covariances;
  if (!estimate.covariances.empty()) {
    for (const std::size_t i : m.estimate_index) {
      const Eigen::Matrix3d& c = estimate.covariances[i];
      const std::string problem = covariance_problem(c);
      if (!problem.empty() && score.covariance_note.empty()) {
        score.covariance_note = "the covariance at " + shortest_text(estimate.poses[i].t_s) + " s (" + estimate.covariance_path + ") " +
                                problem + ": scored as degenerate (NEES inf), as is every such sample";
      }
      covariances.push_back(problem.empty() ? score.alignment.apply_covariance(c) : c);
    }
  }
  score.metrics = compute_trajectory_metrics(m.truth, m.estimate, covariances, settings.rpe_segment_m);
  return score;
}

std::vector<std::pair<std::string, double>> score_values(const TrajectoryScore& score) {
  std::vector<std::pair<std::string, double>> values;
  const auto add = [&](const std::string& what, const ErrorStatistics& s, const char* unit) {
    for (const auto& [name, value] : std::vector<std::pair<const char*, double>>{
             {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std}, {"min", s.min}, {"max", s.max}}) {
      values.emplace_back(what + "_" + name + "_" + unit, value);
    }
  };
  add("ape_translation", score.ape_translation_m, "m");
  add("ape_rotation", score.ape_rotation_rad, "rad");
  add("rpe_translation", score.rpe_translation_m, "m");
  add("rpe_rotation", score.rpe_rotation_rad, "rad");
  for (const auto& value : score.metrics.named_values()) values.push_back(value);
  return values;
}

}  // namespace driftlab
