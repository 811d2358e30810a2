// SPDX-License-Identifier: Apache-2.0
#include "sim/session/run_folder.h"

#include <algorithm>
#include <cinttypes>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "sim/config/build_info.h"
#include "sim/config/json_text.h"
#include "sim/model/world_map.h"
#include "sim/session/owned_folder.h"

namespace driftlab {

namespace fs = std::filesystem;

namespace {

constexpr char kRunFolderKind[] = "run folder";
constexpr char kFailedRunKind[] = "failed run's folder";

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write file");
}

constexpr char kTumHeader[] = "# timestamp tx ty tz qx qy qz qw (map frame; planar: z = 0, rotation about z)\n";

// printf into a string as long as the text: an estimate may be any finite
// number, and %.9f of 1e308 is 319 characters (a fixed buffer cut the row,
// its newline with it).
std::string printed(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printed(const char* format, ...) {
  std::va_list arguments, again;
  va_start(arguments, format);
  va_copy(again, arguments);
  const int length = std::vsnprintf(nullptr, 0, format, arguments);
  va_end(arguments);
  std::string text(static_cast<std::size_t>(std::max(length, 0)), '\0');
  std::vsnprintf(text.data(), text.size() + 1, format, again);
  va_end(again);
  return text;
}

std::string tum_row(double t_s, const Pose2& pose) {
  const double half = 0.5 * pose.theta_rad;
  return printed("%.6f %.9f %.9f 0 0 0 %.12f %.12f\n", t_s, pose.x_m, pose.y_m, std::sin(half), std::cos(half));
}

// The six distinct entries of a symmetric (x, y, θ) covariance.
const char* const kCovarianceNames[] = {"cov_xx_m2", "cov_xy_m2", "cov_xtheta_m_rad",
                                        "cov_yy_m2", "cov_ytheta_m_rad", "cov_thetatheta_rad2"};
const int kCovarianceIndex[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

std::string covariance_header(const std::string& estimator) {
  std::string text = "# t";
  for (const char* name : kCovarianceNames) text += std::string(" ") + name;
  return text + " (map frame, the covariance of " + estimator + ".tum at the same instants)\n";
}

// The six entries, each after `separator`.
std::string covariance_cells(const Eigen::Matrix3d& covariance, char separator) {
  std::string text;
  char cell[48];
  for (const auto& rc : kCovarianceIndex) {
    std::snprintf(cell, sizeof cell, "%c%.9e", separator, covariance(rc[0], rc[1]));
    text += cell;
  }
  return text;
}

std::string csv_header(const std::vector<std::string>& names, const std::vector<bool>& has_covariance,
                       const std::vector<SampleColumns>& sample_columns) {
  std::string text = "t_s,truth_x_m,truth_y_m,truth_theta_rad";
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += "," + names[i] + "_x_m," + names[i] + "_y_m," + names[i] + "_theta_rad";
    if (has_covariance[i]) {
      for (const char* name : kCovarianceNames) text += "," + names[i] + "_" + name;
      text += "," + names[i] + "_nees";
    }
    if (sample_columns[i].count) text += "," + names[i] + "_samples";
    if (sample_columns[i].clusters) text += "," + names[i] + "_clusters," + names[i] + "_cluster_weight";
  }
  return text + "\n";
}

std::string csv_row(double t_s, const Pose2* truth, const std::vector<RecordedEstimate>& estimates,
                    const std::vector<SampleColumns>& sample_columns) {
  char cell[64];
  std::snprintf(cell, sizeof cell, "%.6f", t_s);
  std::string text = cell;
  auto add_pose = [&](const Pose2& pose) { text += printed(",%.9f,%.9f,%.9f", pose.x_m, pose.y_m, pose.theta_rad); };
  if (truth) {
    add_pose(*truth);
  } else {
    text += ",,,";  // a replay without ground truth
  }
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    const RecordedEstimate& estimate = estimates[i];
    add_pose(estimate.pose);
    if (estimate.covariance) {
      text += covariance_cells(*estimate.covariance, ',');
      if (std::isfinite(estimate.nees)) {
        std::snprintf(cell, sizeof cell, ",%.6g", estimate.nees);
        text += cell;
      } else {
        text += ",";
      }
    }
    if (sample_columns[i].count) text += "," + std::to_string(estimate.samples);
    if (sample_columns[i].clusters) {
      const ClusterSummary summary = estimate.clusters.value_or(ClusterSummary{});
      std::snprintf(cell, sizeof cell, ",%zu,%.6f", summary.clusters, summary.chosen_weight);
      text += cell;
    }
  }
  return text + "\n";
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

constexpr char kSonarHeader[] = "t_s,transducer,range_m,max_range,kind,sonar_x_m,sonar_y_m,sonar_theta_rad\n";

std::string sonar_row(const SonarRecord& r) {
  char row[192];
  std::snprintf(row, sizeof row, "%.6f,%d,%.6f,%d,%s,%.6f,%.6f,%.6f\n", r.reading.t_s, r.reading.transducer,
                r.reading.range_m, r.reading.max_range ? 1 : 0, kind_name(r.kind), r.X_map_sonar.x_m, r.X_map_sonar.y_m,
                r.X_map_sonar.theta_rad);
  return row;
}

// One scan a row: the scanner's true pose, each beam's reading as the float
// it is (%.9g survives the float bit for bit), and one letter a beam for what
// made it: h(it), s(hort), m(ax range), r(andom).
std::string laser_header(std::size_t beams) {
  std::string header = "t_s,laser_x_m,laser_y_m,laser_theta_rad,kinds";
  for (std::size_t b = 0; b < beams; ++b) header += ",range_" + std::to_string(b) + "_m";
  return header + "\n";
}

std::string laser_row(const LaserScanRecord& r) {
  char number[48];
  std::snprintf(number, sizeof number, "%.6f,%.6f,%.6f,%.6f,", r.scan.t_s, r.X_map_laser.x_m, r.X_map_laser.y_m,
                r.X_map_laser.theta_rad);
  std::string row = number;
  for (const LaserReturnKind kind : r.kinds) {
    row += kind == LaserReturnKind::kHit ? 'h' : kind == LaserReturnKind::kShort ? 's' : kind == LaserReturnKind::kMaxRange ? 'm' : 'r';
  }
  for (const float range : r.scan.ranges_m) {
    std::snprintf(number, sizeof number, ",%.9g", static_cast<double>(range));
    row += number;
  }
  return row + "\n";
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

std::string metrics_json(const EstimationSetup& setup, const RunResult& result,
                         const std::vector<ExpectationOutcome>& outcomes) {
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, result.trajectory_hash);
  auto pose = [](const Pose2& p) { return JsonValue::array({json_number(p.x_m), json_number(p.y_m), json_number(p.theta_rad)}); };
  JsonValue out = JsonValue::object();
  out["schema_version"] = kJsonSchemaVersion;
  out["driftlab_version"] = driftlab_version();
  out["driftlab_revision"] = driftlab_revision();
  out["scenario"] = setup.name;
  out["scenario_file"] = setup.source_file;
  out["seed"] = result.seed;
  out["sim_time_s"] = json_number(result.sim_time_s);
  out["wall_time_s"] = json_number(result.wall_time_s);
  out["real_time_factor"] = json_number(result.real_time_factor());
  out["physics_steps"] = result.physics_steps;
  out["trajectory_hash"] = hash;
  out["robot_tipped"] = result.robot_tipped;
  out["records"] = result.records;
  out["non_finite_records"] = result.non_finite_records;
  if (result.memory_check) {
    const MemoryOutcome& m = *result.memory_check;
    JsonValue samples = JsonValue::array();
    for (const auto& sample : result.memory) samples.push_back({json_number(sample.t_s), json_number(sample.resident_mb)});
    out["memory"] = {{"samples", samples},          {"after_s", json_number(m.after_s)},
                     {"base_mb", json_number(m.base_mb)}, {"peak_mb", json_number(m.peak_mb)},
                     {"growth", json_number(m.growth)},   {"max_growth", json_number(m.max_growth)},
                     {"passed", m.passed}};
  }
  out["truth_path_length_m"] = json_number(result.estimates.empty() ? 0.0 : result.estimates[0].metrics.truth_path_length_m);
  JsonValue estimators = JsonValue::object();
  for (const auto& estimate : result.estimates) {
    JsonValue metrics = JsonValue::object();
    for (const auto& [name, value] : estimate.metrics.named_values()) {
      metrics[name] = name == "converged" ? json_flag(value) : json_number(value);
    }
    estimators[estimate.name] = metrics;
  }
  out["estimators"] = estimators;
  JsonValue goals = JsonValue::array();
  for (const GoalResult& g : result.goals) {
    goals.push_back({{"artifact", g.artifact},
                     {"goal", pose(g.X_map_goal)},
                     {"reached", g.reached},
                     {"reached_at_s", g.reached ? json_number(g.reached_at_s) : JsonValue()},
                     {"truth", g.reached ? pose(g.X_map_truth) : JsonValue()},
                     {"position_error_m", json_number(g.position_error_m)},
                     {"heading_error_rad", json_number(g.heading_error_rad)}});
  }
  out["goals"] = goals;
  JsonValue events = JsonValue::array();
  for (const RunEvent& e : result.events) events.push_back({{"t_s", json_number(e.t_s)}, {"source", e.source}, {"what", e.what}});
  out["events"] = events;
  JsonValue expectations = JsonValue::array();
  for (const ExpectationOutcome& o : outcomes) {
    const auto& e = o.expectation;
    expectations.push_back({{"estimator", e.estimator},
                            {"metric", e.metric},
                            {"value", json_number(o.value)},
                            {"min", e.min ? json_number(*e.min) : JsonValue()},
                            {"max", e.max ? json_number(*e.max) : JsonValue()},
                            {"passed", o.passed}});
  }
  out["expectations"] = expectations;
  out["passed"] = run_passed(result, outcomes);
  return json_document(out);
}

RunFolderWriter::RunFolderWriter(const std::string& directory) {
  fs::path target = fs::path(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "runs/x/" names runs/x
  if (target.empty()) throw std::runtime_error("the run folder path is empty");
  std::error_code error;
  lock_ = std::make_unique<FolderLock>(target, kRunFolderKind);
  check_replaceable(target, kRunFolderKind);
  remove_stale_staging(target);
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), error);
  target_ = target.string();
  staging_ = target_ + ".partial-" + std::to_string(::getpid());
  create_staging_folder(staging_);
}

RunFolderWriter::~RunFolderWriter() {
  if (finished_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

std::ofstream RunFolderWriter::open(const std::string& name) {
  std::ofstream out(fs::path(staging_) / name, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error((fs::path(staging_) / name).string() + ": cannot write file");
  return out;
}

void RunFolderWriter::begin_trajectories(const std::vector<std::string>& estimator_names,
                                         const std::vector<bool>& has_covariance,
                                         const std::vector<SampleColumns>& sample_columns) {
  if (truth_tum_.is_open()) throw std::logic_error("RunFolderWriter::begin_trajectories called twice");
  names_ = estimator_names;
  has_covariance_ = has_covariance;
  sample_columns_ = sample_columns;
  sample_columns_.resize(names_.size());
  truth_tum_ = open("truth.tum");
  truth_tum_ << kTumHeader;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    estimate_tum_.push_back(open(names_[i] + ".tum"));
    estimate_tum_.back() << kTumHeader;
    estimate_cov_.emplace_back();
    if (has_covariance_[i]) {
      estimate_cov_.back() = open(names_[i] + ".cov");
      estimate_cov_.back() << covariance_header(names_[i]);
    }
  }
  csv_ = open("trajectory.csv");
  csv_ << csv_header(names_, has_covariance_, sample_columns_);
}

void RunFolderWriter::write_sample(double t_s, const Pose2* truth, const std::vector<RecordedEstimate>& estimates) {
  if (!truth_tum_.is_open()) throw std::logic_error("RunFolderWriter::write_sample before begin_trajectories");
  if (truth) truth_tum_ << tum_row(t_s, *truth);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%.6f", t_s);
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    estimate_tum_[i] << tum_row(t_s, estimates[i].pose);
    if (estimates[i].covariance) estimate_cov_[i] << stamp << covariance_cells(*estimates[i].covariance, ' ') << "\n";
  }
  csv_ << csv_row(t_s, truth, estimates, sample_columns_);
}

void RunFolderWriter::write_sonar(const SonarRecord& record) {
  if (!sonar_csv_.is_open()) {
    sonar_csv_ = open("sonar.csv");
    sonar_csv_ << kSonarHeader;
  }
  sonar_csv_ << sonar_row(record);
}

void RunFolderWriter::write_laser_scan(const LaserScanRecord& record) {
  if (!laser_csv_.is_open()) {
    laser_csv_ = open("laser.csv");
    laser_csv_ << laser_header(record.scan.ranges_m.size());
  }
  laser_csv_ << laser_row(record);
}

void RunFolderWriter::finish(const EstimationSetup& setup, const RunResult& result,
                             const std::vector<ExpectationOutcome>& outcomes,
                             const std::vector<std::pair<std::string, std::string>>& extra_files) {
  if (finished_) throw std::logic_error("RunFolderWriter::finish called twice");
  const fs::path staging = staging_;
  if (!truth_tum_.is_open()) begin_trajectories({}, {});  // a run with no record
  std::vector<std::ofstream*> streams = {&truth_tum_, &csv_, &sonar_csv_, &laser_csv_};
  for (auto& s : estimate_tum_) streams.push_back(&s);
  for (auto& s : estimate_cov_) streams.push_back(&s);
  for (std::ofstream* stream : streams) {
    if (!stream->is_open()) continue;
    stream->close();
    if (!*stream) throw std::runtime_error(staging_ + ": cannot write the trajectory files");
  }
  write_file(staging / "map.csv", map_text(setup.world));
  for (const Snapshot& snapshot : result.snapshots) write_file(staging / snapshot.file_name, snapshot.png);
  for (const EstimateResult& estimate : result.estimates) {
    if (!estimate.diagnostics.empty()) write_file(staging / (estimate.name + ".log"), estimate.diagnostics);
  }
  // The config as it was read at the start, whatever became of the file since.
  if (!setup.source_text.empty()) {
    write_file(staging / "scenario.yaml", setup.source_text);
  } else {
    fs::copy_file(setup.source_file, staging / "scenario.yaml", fs::copy_options::overwrite_existing);
  }
  for (const auto& [name, text] : extra_files) {
    fs::create_directories((staging / name).parent_path());
    write_file(staging / name, text);
  }
  write_file(staging / "metrics.json", metrics_json(setup, result, outcomes));
  seal_staging_folder(staging);
  write_owned_marker(staging, kRunFolderKind);
  replace_owned_folder(staging, target_, kRunFolderKind);
  finished_ = true;
}

std::string write_failed_run_folder(const std::string& directory, const EstimationSetup& setup, const std::string& error,
                                    const std::string& estimator, const std::string& log) {
  fs::path target = fs::path(directory).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  target += ".failed";
  const FolderLock lock(target, kFailedRunKind);
  check_replaceable(target, kFailedRunKind);
  remove_stale_staging(target);
  std::error_code ignored;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ignored);
  const fs::path staging = target.string() + ".partial-" + std::to_string(::getpid());
  create_staging_folder(staging);
  try {
    JsonValue out = JsonValue::object();
    out["status"] = "error";
    out["error"] = error;
    out["estimator"] = estimator;
    out["log"] = estimator + ".log";
    out["scenario"] = setup.name;
    write_file(staging / "error.json", json_document(out));
    write_file(staging / (estimator + ".log"), log);
    if (!setup.source_text.empty()) write_file(staging / "scenario.yaml", setup.source_text);
    seal_staging_folder(staging);
    write_owned_marker(staging, kFailedRunKind);
    replace_owned_folder(staging, target, kFailedRunKind);
  } catch (...) {
    fs::remove_all(staging, ignored);
    throw;
  }
  return target.string();
}

void write_run_folder(const std::string& directory, const EstimationSetup& setup, const RunResult& result,
                      const std::vector<ExpectationOutcome>& outcomes,
                      const std::vector<std::pair<std::string, std::string>>& extra_files) {
  RunFolderWriter writer(directory);
  std::vector<std::string> names;
  std::vector<bool> has_covariance;
  std::vector<SampleColumns> sample_columns;
  for (const EstimateResult& estimate : result.estimates) {
    names.push_back(estimate.name);
    has_covariance.push_back(!estimate.covariances.empty());
    sample_columns.push_back({!estimate.sample_counts.empty(), !estimate.clusters.empty()});
  }
  writer.begin_trajectories(names, has_covariance, sample_columns);
  const std::size_t records = result.estimates.empty() ? result.truth.size() : result.estimates[0].trajectory.size();
  std::vector<RecordedEstimate> recorded(result.estimates.size());
  for (std::size_t k = 0; k < records; ++k) {
    const TimedPose* truth = result.truth.empty() ? nullptr : &result.truth[k];
    for (std::size_t i = 0; i < result.estimates.size(); ++i) {
      const EstimateResult& estimate = result.estimates[i];
      recorded[i].pose = estimate.trajectory[k].pose;
      recorded[i].covariance.reset();
      if (has_covariance[i]) recorded[i].covariance = estimate.covariances[k];
      recorded[i].nees = has_covariance[i] && k < estimate.nees.size() ? estimate.nees[k] : std::nan("");
      recorded[i].samples = k < estimate.sample_counts.size() ? estimate.sample_counts[k] : 0;
      recorded[i].clusters.reset();
      if (k < estimate.clusters.size()) recorded[i].clusters = estimate.clusters[k];
    }
    writer.write_sample(truth ? truth->t_s : result.estimates[0].trajectory[k].t_s, truth ? &truth->pose : nullptr,
                        recorded);
  }
  for (const SonarRecord& record : result.sonar) writer.write_sonar(record);
  for (const LaserScanRecord& record : result.laser) writer.write_laser_scan(record);
  writer.finish(setup, result, outcomes, extra_files);
}

}  // namespace driftlab
