// SPDX-License-Identifier: Apache-2.0
#include "sim/run/run_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/session/estimation_session.h"

namespace driftlab {

namespace {

// The largest a run folder's text gets for one item (trajectory.csv's
// columns, the .tum and .cov lines, sonar.csv), from the formats' widths.
constexpr double kTruthRecordBytes = 120.0;
constexpr double kEstimateRecordBytes = 300.0;   // with its covariance and NEES
constexpr double kSonarReadingBytes = 90.0;
constexpr double kEncoderReadingBytes = 130.0;   // the --record log's lines: ticks, and truth at full precision
constexpr double kLaserBeamBytes = 17.0;         // laser.csv's range (%.9g) and log/laser.txt's range and kind
constexpr double kLaserBeamRecordBytes = 5.0;    // in memory: a float range and a kind
constexpr double kSweepRunBytes = 2000.0;        // a sweep's record of a run and its sweep.csv row, twice over
constexpr double kSweepEstimatorBytes = 1000.0;  // the same for each estimator's metrics
constexpr double kSnapshotPngBytesPerPixel = 0.25;  // the pictures are mostly flat colour: PNG keeps a twentieth of that
// In memory.
constexpr double kRecordBytes = 120.0;           // a recorded run's pose, covariance and NEES
constexpr double kSonarRecordBytes = 64.0;
constexpr double kEncoderRecordBytes = 56.0;     // a reading and the truth then

std::string bytes_text(double bytes) {
  char text[32];
  if (bytes >= 1e9) {
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
  } else {
    std::snprintf(text, sizeof text, "%.0f MB", bytes / 1e6);
  }
  return text;
}

// Six significant digits: 86400 and 0.005 as they are written.
std::string number_text(double value, int digits = 6) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

double snapshot_frames(const Scenario& s) {
  double frames = 0.0;
  for (const SnapshotRequest& r : s.snapshots) {
    frames += frames_taken(r, s.duration_s);
  }
  return frames;
}

}  // namespace

RunCost estimate_run_cost(const Scenario& s, bool record) {
  RunCost cost;
  cost.simulated_s = s.duration_s;
  cost.physics_steps = std::ceil(s.duration_s / s.physics.step_s);
  const double records = std::floor(s.duration_s / s.record_period_s) + 1.0;
  const double estimators = static_cast<double>(s.estimators.size());
  const bool sonar = s.sonar.enabled && !s.robot.sonars.empty();
  const double readings = sonar ? std::floor(s.duration_s / s.sonar.slot_s) : 0.0;
  const double encoder_samples = std::floor(s.duration_s / s.encoder_period_s);
  const bool laser = s.laser.enabled && s.robot.laser;
  const double scans = laser ? std::floor(s.duration_s * s.robot.laser->rate_hz) + 1.0 : 0.0;
  const double beams = laser ? static_cast<double>(s.robot.laser->beams) : 0.0;
  const double frames = snapshot_frames(s);
  const double pixels = static_cast<double>(s.snapshot_options.width_px) * s.snapshot_options.height_px;

  cost.sweep_record_bytes = kSweepRunBytes + estimators * kSweepEstimatorBytes;
  const double trajectories = records * (kTruthRecordBytes + estimators * kEstimateRecordBytes);
  cost.folder_bytes = trajectories + readings * kSonarReadingBytes + scans * beams * kLaserBeamBytes +
                      frames * pixels * kSnapshotPngBytesPerPixel + (record ? encoder_samples * kEncoderReadingBytes : 0.0);
  cost.folder_driver = number_text(estimators) + " estimators' records every " + number_text(s.record_period_s) +
                       " s (record.period_s) over " + number_text(s.duration_s) + " s (duration_s)";
  if (readings * kSonarReadingBytes > trajectories) {
    cost.folder_driver = "a sonar reading every " + number_text(s.sonar.slot_s) + " s (sonar.slot_s) over " +
                         number_text(s.duration_s) + " s (duration_s)";
  }
  if (scans * beams * kLaserBeamBytes > std::max(trajectories, readings * kSonarReadingBytes)) {
    cost.folder_driver = number_text(scans) + " laser scans of " + number_text(beams) + " beams (the URDF's laser) over " +
                         number_text(s.duration_s) + " s (duration_s)";
  }
  if (frames * pixels * kSnapshotPngBytesPerPixel > cost.folder_bytes / 2.0) {
    cost.folder_driver = number_text(frames) + " snapshots of " + number_text(pixels / 1e6) + " Mpx (snapshots, snapshot size)";
  }

  // A run streams its records to the folder and keeps the last kTrailRecords;
  // a recorded run keeps everything for its log.
  double largest = 0.0;
  const auto held = [&](double bytes, std::string why) {
    cost.memory_bytes += bytes;
    if (bytes > largest) largest = bytes, cost.memory_driver = std::move(why);
  };
  held(frames * pixels * kSnapshotPngBytesPerPixel + 8.0 * pixels, "the snapshots (snapshots, snapshot size)");
  // A streaming run keeps its last kTrailRecords scans (a snapshot draws the latest).
  held(std::min(scans, static_cast<double>(kTrailRecords)) * beams * kLaserBeamRecordBytes, "the laser's latest scans");
  if (record) {
    held(records * estimators * kRecordBytes + readings * kSonarRecordBytes + encoder_samples * kEncoderRecordBytes +
             scans * beams * kLaserBeamRecordBytes,
         "every record and reading of a recorded run over " + number_text(s.duration_s) + " s (duration_s; --record)");
  }
  // Each estimator's own, as its type counts it (sample sets, a filter's map tables).
  for (const EstimatorConfig& e : s.estimators) {
    if (!e.type->held_memory) continue;
    for (HeldMemory& memory : e.type->held_memory(e, s.world)) held(memory.bytes, std::move(memory.why));
  }
  return cost;
}

std::string run_cost_excess(const RunCost& cost, const CostLimits& limits) {
  if (cost.simulated_s > limits.simulated_s || cost.physics_steps > limits.physics_steps) {
    return "would simulate " + number_text(cost.simulated_s / 86400.0, 3) + " days in " + number_text(cost.physics_steps, 3) +
           " physics steps (duration_s, physics.step_s); the limit is a day, " + number_text(limits.physics_steps, 3) + " steps";
  }
  if (cost.folder_bytes > limits.folder_bytes) {
    return "would write about " + bytes_text(cost.folder_bytes) + " (" + cost.folder_driver + "); the limit is " +
           bytes_text(limits.folder_bytes);
  }
  if (cost.memory_bytes > limits.memory_bytes) {
    return "would hold about " + bytes_text(cost.memory_bytes) + " of memory (mostly " + cost.memory_driver +
           "); the limit is " + bytes_text(limits.memory_bytes);
  }
  return {};
}

std::string sweep_cost_excess(const RunCost& per_run, double runs, int workers, const CostLimits& limits) {
  RunCost run = per_run;
  run.folder_bytes = 0.0;  // a sweep's runs write no run folders
  if (const std::string excess = run_cost_excess(run, limits); !excess.empty()) return "each run " + excess;
  const double together = per_run.memory_bytes * std::min(static_cast<double>(workers), runs);
  if (together > limits.memory_bytes) {
    return "would hold about " + bytes_text(together) + " of memory on " + std::to_string(workers) +
           " workers together (each mostly " + per_run.memory_driver + "); the limit is " + bytes_text(limits.memory_bytes) +
           " (fewer workers: -j)";
  }
  if (per_run.simulated_s * runs > limits.sweep_simulated_s) {
    return "would simulate " + number_text(per_run.simulated_s * runs / 86400.0, 3) + " days in all (" + number_text(runs, 3) +
           " runs of " + number_text(per_run.simulated_s) + " s); the limit is 30 days";
  }
  if (per_run.sweep_record_bytes * runs > limits.folder_bytes) {
    return "would write about " + bytes_text(per_run.sweep_record_bytes * runs) + " of records (" + number_text(runs, 3) +
           " runs); the limit is " + bytes_text(limits.folder_bytes);
  }
  return {};
}

}  // namespace driftlab
