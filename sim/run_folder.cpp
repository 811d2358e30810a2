#include "sim/run_folder.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "sim/json_text.h"
#include "sim/world_map.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write file");
}

std::string tum_text(const Trajectory& trajectory) {
  std::string text = "# timestamp tx ty tz qx qy qz qw (map frame; planar: z = 0, rotation about z)\n";
  char line[256];
  for (const TimedPose& sample : trajectory) {
    const double half = 0.5 * sample.pose.theta_rad;
    std::snprintf(line, sizeof line, "%.6f %.9f %.9f 0 0 0 %.12f %.12f\n", sample.t_s, sample.pose.x_m,
                  sample.pose.y_m, std::sin(half), std::cos(half));
    text += line;
  }
  return text;
}

// The six distinct entries of a symmetric (x, y, θ) covariance.
const char* const kCovarianceNames[] = {"cov_xx_m2", "cov_xy_m2", "cov_xtheta_m_rad",
                                        "cov_yy_m2", "cov_ytheta_m_rad", "cov_thetatheta_rad2"};
const int kCovarianceIndex[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

std::string covariance_text(const EstimateResult& estimate) {
  std::string text = "# t";
  for (const char* name : kCovarianceNames) text += std::string(" ") + name;
  text += " (map frame, the covariance of " + estimate.name + ".tum at the same instants)\n";
  char cell[48];
  for (std::size_t i = 0; i < estimate.covariances.size(); ++i) {
    std::snprintf(cell, sizeof cell, "%.6f", estimate.trajectory[i].t_s);
    text += cell;
    for (const auto& rc : kCovarianceIndex) {
      std::snprintf(cell, sizeof cell, " %.9e", estimate.covariances[i](rc[0], rc[1]));
      text += cell;
    }
    text += "\n";
  }
  return text;
}

std::string csv_text(const RunResult& result) {
  std::string text = "t_s,truth_x_m,truth_y_m,truth_theta_rad";
  for (const EstimateResult& estimate : result.estimates) {
    text += "," + estimate.name + "_x_m," + estimate.name + "_y_m," + estimate.name + "_theta_rad";
    if (estimate.covariances.empty()) continue;
    for (const char* name : kCovarianceNames) text += "," + estimate.name + "_" + name;
    text += "," + estimate.name + "_nees";
  }
  text += "\n";
  char cell[64];
  for (std::size_t i = 0; i < result.truth.size(); ++i) {
    std::snprintf(cell, sizeof cell, "%.6f", result.truth[i].t_s);
    text += cell;
    auto add_pose = [&](const Pose2& pose) {
      std::snprintf(cell, sizeof cell, ",%.9f,%.9f,%.9f", pose.x_m, pose.y_m, pose.theta_rad);
      text += cell;
    };
    add_pose(result.truth[i].pose);
    for (const EstimateResult& estimate : result.estimates) {
      add_pose(estimate.trajectory[i].pose);
      if (estimate.covariances.empty()) continue;
      for (const auto& rc : kCovarianceIndex) {
        std::snprintf(cell, sizeof cell, ",%.9e", estimate.covariances[i](rc[0], rc[1]));
        text += cell;
      }
      if (std::isfinite(estimate.nees[i])) {
        std::snprintf(cell, sizeof cell, ",%.6g", estimate.nees[i]);
        text += cell;
      } else {
        text += ",";
      }
    }
    text += "\n";
  }
  return text;
}

const char* kind_name(SonarReturnKind kind) {
  switch (kind) {
    case SonarReturnKind::kUniform: return "uniform";
    case SonarReturnKind::kFalsePositive: return "false_positive";
    case SonarReturnKind::kDirect: return "direct";
    case SonarReturnKind::kMultiReflection: return "multi_reflection";
    case SonarReturnKind::kMaxRange: return "max_range";
  }
  return "";
}

std::string sonar_text(const RunResult& result) {
  std::string text = "t_s,transducer,range_m,max_range,kind,sonar_x_m,sonar_y_m,sonar_theta_rad\n";
  char row[192];
  for (const SonarRecord& r : result.sonar) {
    std::snprintf(row, sizeof row, "%.6f,%d,%.6f,%d,%s,%.6f,%.6f,%.6f\n", r.reading.t_s, r.reading.transducer,
                  r.reading.range_m, r.reading.max_range ? 1 : 0, kind_name(r.kind), r.X_map_sonar.x_m,
                  r.X_map_sonar.y_m, r.X_map_sonar.theta_rad);
    text += row;
  }
  return text;
}

// The 2-D map's outline, one segment a row, for plots.
std::string map_text(const WorldDescription& world) {
  std::string text = "x1_m,y1_m,x2_m,y2_m\n";
  char row[128];
  for (const Segment2& s : build_map(world).segments()) {
    std::snprintf(row, sizeof row, "%.6f,%.6f,%.6f,%.6f\n", s.from_m.x(), s.from_m.y(), s.to_m.x(), s.to_m.y());
    text += row;
  }
  return text;
}

}  // namespace

std::string metrics_json(const Scenario& scenario, const RunResult& result,
                         const std::vector<ExpectationOutcome>& outcomes) {
  std::ostringstream out;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, result.trajectory_hash);
  bool passed = !result.robot_tipped;
  for (const auto& outcome : outcomes) passed = passed && outcome.passed;
  out << "{\n";
  out << "  \"scenario\": " << json_string(scenario.name) << ",\n";
  out << "  \"scenario_file\": " << json_string(scenario.source_file) << ",\n";
  out << "  \"seed\": " << result.seed << ",\n";
  out << "  \"sim_time_s\": " << json_number(result.sim_time_s) << ",\n";
  out << "  \"wall_time_s\": " << json_number(result.wall_time_s) << ",\n";
  out << "  \"real_time_factor\": " << json_number(result.real_time_factor()) << ",\n";
  out << "  \"physics_steps\": " << result.physics_steps << ",\n";
  out << "  \"trajectory_hash\": \"" << hash << "\",\n";
  out << "  \"robot_tipped\": " << (result.robot_tipped ? "true" : "false") << ",\n";
  out << "  \"truth_path_length_m\": "
      << json_number(result.estimates.empty() ? 0.0 : result.estimates[0].metrics.truth_path_length_m) << ",\n";
  out << "  \"estimators\": {";
  for (std::size_t i = 0; i < result.estimates.size(); ++i) {
    out << (i ? ",\n" : "\n") << "    " << json_string(result.estimates[i].name) << ": {";
    const auto values = result.estimates[i].metrics.named_values();
    for (std::size_t j = 0; j < values.size(); ++j) {
      out << (j ? ", " : "") << json_string(values[j].first) << ": " << json_number(values[j].second);
    }
    out << "}";
  }
  out << "\n  },\n";
  out << "  \"goals\": [";
  for (std::size_t i = 0; i < result.goals.size(); ++i) {
    const GoalResult& g = result.goals[i];
    auto pose = [](const Pose2& p) {
      return "[" + json_number(p.x_m) + ", " + json_number(p.y_m) + ", " + json_number(p.theta_rad) + "]";
    };
    out << (i ? ",\n" : "\n") << "    {\"artifact\": " << json_string(g.artifact) << ", \"goal\": " << pose(g.X_map_goal)
        << ", \"reached\": " << (g.reached ? "true" : "false")
        << ", \"reached_at_s\": " << (g.reached ? json_number(g.reached_at_s) : "null")
        << ", \"truth\": " << (g.reached ? pose(g.X_map_truth) : "null")
        << ", \"position_error_m\": " << json_number(g.position_error_m)
        << ", \"heading_error_rad\": " << json_number(g.heading_error_rad) << "}";
  }
  out << (result.goals.empty() ? "],\n" : "\n  ],\n");
  out << "  \"events\": [";
  for (std::size_t i = 0; i < result.events.size(); ++i) {
    const RunEvent& e = result.events[i];
    out << (i ? ",\n" : "\n") << "    {\"t_s\": " << json_number(e.t_s) << ", \"source\": " << json_string(e.source)
        << ", \"what\": " << json_string(e.what) << "}";
  }
  out << (result.events.empty() ? "],\n" : "\n  ],\n");
  out << "  \"expectations\": [";
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& e = outcomes[i].expectation;
    out << (i ? ",\n" : "\n") << "    {\"estimator\": " << json_string(e.estimator)
        << ", \"metric\": " << json_string(e.metric) << ", \"value\": " << json_number(outcomes[i].value)
        << ", \"min\": " << (e.min ? json_number(*e.min) : "null")
        << ", \"max\": " << (e.max ? json_number(*e.max) : "null")
        << ", \"passed\": " << (outcomes[i].passed ? "true" : "false") << "}";
  }
  out << (outcomes.empty() ? "],\n" : "\n  ],\n");
  out << "  \"passed\": " << (passed ? "true" : "false") << "\n";
  out << "}\n";
  return out.str();
}

void write_run_folder(const std::string& directory, const Scenario& scenario, const RunResult& result,
                      const std::vector<ExpectationOutcome>& outcomes,
                      const std::vector<std::pair<std::string, std::string>>& extra_files) {
  fs::path target = fs::path(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "runs/x/" names runs/x
  if (target.empty()) throw std::runtime_error("the run folder path is empty");
  std::error_code error;
  if (fs::exists(target) && !(fs::is_directory(target) && fs::exists(target / "metrics.json"))) {
    throw std::runtime_error(target.string() +
                             ": exists and is not a driftlab run folder (no metrics.json); refusing to replace it");
  }
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), error);
  const fs::path staging = target.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(staging, error);
  if (!fs::create_directory(staging, error)) {
    throw std::runtime_error(staging.string() + ": cannot create directory: " + error.message());
  }
  try {
    write_file(staging / "truth.tum", tum_text(result.truth));
    for (const EstimateResult& estimate : result.estimates) {
      write_file(staging / (estimate.name + ".tum"), tum_text(estimate.trajectory));
      if (!estimate.covariances.empty()) write_file(staging / (estimate.name + ".cov"), covariance_text(estimate));
    }
    write_file(staging / "trajectory.csv", csv_text(result));
    write_file(staging / "map.csv", map_text(scenario.world));
    if (!result.sonar.empty()) write_file(staging / "sonar.csv", sonar_text(result));
    for (const Snapshot& snapshot : result.snapshots) write_file(staging / snapshot.file_name, snapshot.png);
    fs::copy_file(scenario.source_file, staging / "scenario.yaml", fs::copy_options::overwrite_existing);
    for (const auto& [name, text] : extra_files) {
      fs::create_directories((staging / name).parent_path());
      write_file(staging / name, text);
    }
    write_file(staging / "metrics.json", metrics_json(scenario, result, outcomes));
    if (fs::exists(target)) fs::remove_all(target);
    fs::rename(staging, target);
  } catch (const std::exception& e) {
    fs::remove_all(staging, error);
    throw std::runtime_error(std::string(e.what()));
  }
}

}  // namespace driftlab
