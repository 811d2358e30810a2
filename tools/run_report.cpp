// SPDX-License-Identifier: Apache-2.0
#include "tools/run_report.h"
#include "tools/command_output.h"

#include "sim/session/run_folder.h"

#include <cmath>
#include <cstdio>

namespace driftlab {

namespace {

constexpr int kExitPassed = 0;
constexpr int kExitThresholdMissed = 1;

void print_table(const RunResult& result) {
  std::printf("%-18s %9s %9s %9s %16s %9s %8s %6s\n", "estimator", "ATE m", "RPE m/m", "final m", "final heading",
              "max m", "NEES", "in95");
  for (const auto& estimate : result.estimates) {
    const auto& m = estimate.metrics;
    std::printf("%-18s %9.4f %9.4f %9.4f %7.4f rad %4.1f° %9.4f", estimate.name.c_str(), m.ate_rmse_m,
                m.rpe_trans_m_per_m, m.final_position_error_m, m.final_heading_error_rad,
                m.final_heading_error_rad * 180.0 / M_PI, m.max_position_error_m);
    // A NEES of inf is a degenerate covariance somewhere (counted below); "-" no covariance.
    if (std::isfinite(m.nees_mean) || std::isinf(m.nees_mean)) {
      std::printf(" %8.2f", m.nees_mean);
    } else {
      std::printf(" %8s", "-");
    }
    if (!estimate.covariances.empty() && std::isfinite(m.in_95_ellipse_fraction)) {
      std::printf(" %5.0f%%\n", 100.0 * m.in_95_ellipse_fraction);
    } else {
      std::printf(" %6s\n", "-");
    }
  }
  for (const auto& estimate : result.estimates) {
    const double degenerate = estimate.metrics.degenerate_covariance_samples;
    if (degenerate > 0) {
      std::printf("%s: %.0f sample(s) with a degenerate covariance (claimed below 10 um or 10 urad where the error was over 0.1 mm "
                  "or 0.1 mrad, or no covariance at all), each scored NEES inf and outside the ellipse\n",
                  estimate.name.c_str(), degenerate);
    }
  }
  // Localization: when an estimate first settled within 0.3 m and 10° for good.
  for (const auto& estimate : result.estimates) {
    const auto& m = estimate.metrics;
    if (!estimate.localizes) continue;
    if (m.converged == 0.0) {
      std::printf("%s never settled within 0.3 m and 10 deg for the rest of the run\n", estimate.name.c_str());
    } else if (m.convergence_time_s > 0.0) {
      std::printf("%s converged at %.1f s (within 0.3 m and 10 deg from then on); ATE after that %.4f m\n",
                  estimate.name.c_str(), m.convergence_time_s, m.ate_after_convergence_m);
    }
  }
  constexpr std::size_t kEventsShown = 8;
  for (std::size_t i = 0; i < result.events.size() && i < kEventsShown; ++i) {
    const auto& e = result.events[i];
    std::printf("event %7.2f s %s: %s\n", e.t_s, e.source.c_str(), e.what.c_str());
  }
  if (result.events.size() > kEventsShown) {
    std::printf("... and %zu more events (metrics.json)\n", result.events.size() - kEventsShown);
  }
}

}  // namespace

int report_run(const RunResult& result, const std::vector<ExpectationOutcome>& outcomes,
               const std::string& out_dir) {
  note_output_folder(out_dir);
  print_table(result);
  for (const auto& goal : result.goals) {
    if (goal.reached) {
      std::printf("goal %-14s reached at %6.1f s: %.3f m and %.3f rad (%.1f°) from it by ground truth\n",
                  goal.artifact.c_str(), goal.reached_at_s, goal.position_error_m, goal.heading_error_rad,
                  goal.heading_error_rad * 180.0 / M_PI);
    } else {
      std::printf("goal %-14s not reached\n", goal.artifact.c_str());
    }
  }
  int failed = 0;
  for (const auto& outcome : outcomes) {
    if (!outcome.passed) {
      std::printf("FAILED %s\n", outcome.describe().c_str());
      ++failed;
    }
  }
  if (result.robot_tipped) {
    std::printf("FAILED the robot tipped over at t = %.2f s; the run stopped there\n", result.sim_time_s);
    ++failed;
  }
  const int thresholds_failed = failed - (result.robot_tipped ? 1 : 0);
  if (result.non_finite_records > 0) {
    std::printf("FAILED %zu of %zu records had an estimate that was NaN or infinite\n", result.non_finite_records,
                result.records);
    ++failed;
  }
  if (result.memory_check) {
    std::printf("%s %s\n", result.memory_check->passed ? "held" : "FAILED", result.memory_check->describe().c_str());
    if (!result.memory_check->passed) ++failed;
  }
  std::printf("thresholds: %zu of %zu held\n", outcomes.size() - static_cast<std::size_t>(thresholds_failed),
              outcomes.size());
  for (const auto& snapshot : result.snapshots) {
    std::printf("snapshot: %s/%s (rendered in %.0f ms)\n", out_dir.c_str(), snapshot.file_name.c_str(), snapshot.render_ms);
  }
  std::printf("run folder: %s\n", out_dir.c_str());
  return failed ? kExitThresholdMissed : kExitPassed;
}

void keep_failed_run(const EstimatorFailure& failure, const std::string& out_dir, const EstimationSetup& setup) {
  if (failure.estimator().empty() || failure.log().empty()) throw failure;
  std::string kept;
  try {
    kept = write_failed_run_folder(out_dir, setup, failure.what(), failure.estimator(), failure.log());
  } catch (const std::exception& e) {
    throw EstimatorFailure(std::string(failure.what()) + " (its log could not be kept: " + e.what() + ")");
  }
  throw EstimatorFailure(std::string(failure.what()) + "; its whole log: " + kept + "/" + failure.estimator() + ".log");
}

}  // namespace driftlab
