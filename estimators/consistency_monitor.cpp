// SPDX-License-Identifier: Apache-2.0
#include "estimators/consistency_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "estimators/random_stream.h"
#include "estimators/statistics.h"

namespace driftlab {

namespace {

constexpr double kClip = 2.5;
constexpr long kCalibrationReadings = 2'000'000;
constexpr double kNoCalibration = 1e300;  // a calibration's own first stage is not calibrated

// The calibrations made so far in this process: a sweep's worker builds a
// filter a seed, each with the same test. Keyed by what the simulation
// reads (the windows and bounds); at most kMostRemembered.
struct Calibration {
  double window_readings, slow_window_readings, z, slow_z;
  double alarms_per_reading;
};
constexpr std::size_t kMostRemembered = 64;
std::mutex calibrations_mutex;
std::vector<Calibration> calibrations;

double calibrated_alarms_per_reading(const ConsistencyMonitorSettings& settings) {
  const auto same = [&](const Calibration& c) {
    return c.window_readings == settings.window_readings && c.slow_window_readings == settings.slow_window_readings &&
           c.z == settings.z && c.slow_z == settings.slow_z;
  };
  {
    std::lock_guard<std::mutex> lock(calibrations_mutex);
    const auto found = std::find_if(calibrations.begin(), calibrations.end(), same);
    if (found != calibrations.end()) return found->alarms_per_reading;
  }
  const double rate = ConsistencyMonitor::simulated_alarms_per_reading(settings, kCalibrationReadings);
  std::lock_guard<std::mutex> lock(calibrations_mutex);
  if (calibrations.size() >= kMostRemembered) calibrations.erase(calibrations.begin());
  calibrations.push_back({settings.window_readings, settings.slow_window_readings, settings.z, settings.slow_z, rate});
  return rate;
}

}  // namespace

void ConsistencyMonitor::forget_calibrations() {
  std::lock_guard<std::mutex> lock(calibrations_mutex);
  calibrations.clear();
}

ConsistencyMonitor::ConsistencyMonitor(const ConsistencyMonitorSettings& settings) : settings_(settings) {
  if (!(settings.window_readings >= 2.0 && settings.slow_window_readings >= 2.0 && settings.z > 0.0 &&
        settings.slow_z > 0.0 && settings.false_alarms_per_hour > 0.0 && settings.readings_per_second > 0.0)) {
    throw std::invalid_argument("consistency monitor: windows >= 2 readings, bounds, rate and reading rate > 0");
  }
  if (settings.false_alarms_per_hour >= kNoCalibration) return;
  alarms_per_hour_ = calibrated_alarms_per_reading(settings) * settings.readings_per_second * 3600.0;
  confirmation_level_ = alarms_per_hour_ > 0.0 ? std::min(1.0, settings.false_alarms_per_hour / alarms_per_hour_) : 1.0;
}

double ConsistencyMonitor::simulated_alarms_per_reading(const ConsistencyMonitorSettings& settings, long readings) {
  ConsistencyMonitorSettings quiet = settings;
  quiet.false_alarms_per_hour = kNoCalibration;
  ConsistencyMonitor first_stage(quiet);
  RandomStream random(1, "consistency monitor calibration");
  long alarms = 0, skip = 0;
  for (long k = 0; k < readings; ++k) {
    const double standardized = std::clamp(random.normal(0.0, 1.0), -kClip, kClip);
    if (skip > 0) {  // the re-test's fresh readings, then a restart
      if (--skip == 0) first_stage.reset();
      continue;
    }
    const int alarm = first_stage.step_memories(standardized);
    if (alarm < 0) continue;
    ++alarms;
    skip = std::lround(alarm == 0 ? settings.window_readings : settings.slow_window_readings);
  }
  return static_cast<double>(alarms) / static_cast<double>(readings);
}

void ConsistencyMonitor::reset() {
  sum_ = variance_ = {0.0, 0.0};
  readings_ = 0;
  retest_memory_ = -1;
}

double ConsistencyMonitor::evidence() const {
  return std::clamp(1.0 - std::exp(mean_log_deviation_), 0.0, 1.0);
}

int ConsistencyMonitor::step_memories(double standardized) {
  const double windows[2] = {settings_.window_readings, settings_.slow_window_readings};
  const double bounds[2] = {settings_.z, settings_.slow_z};
  int alarm = -1;
  for (int k = 0; k < 2; ++k) {
    const double keep = 1.0 - 1.0 / windows[k];
    sum_[k] = keep * sum_[k] + standardized;
    variance_[k] = keep * keep * variance_[k] + 1.0;
    const double z = sum_[k] / std::sqrt(variance_[k]);
    if (z < -bounds[k] && alarm < 0) {
      alarm = k;
      alarm_z_ = z;
    }
  }
  return ++readings_ < settings_.window_readings ? -1 : alarm;
}

ConsistencyMonitor::Verdict ConsistencyMonitor::add(double deviation, double variance) {
  const double standardized = variance > 0.0 ? std::clamp(deviation / std::sqrt(variance), -kClip, kClip) : 0.0;
  if (retest_memory_ >= 0) {
    // The re-test sums fresh readings alone, each of unit variance (less,
    // clipped: the test errs towards quiet).
    retest_sum_ += standardized;
    retest_log_deviation_ += standardized * std::sqrt(std::max(0.0, variance));
    ++retest_count_;
    if (--retest_left_ > 0) return Verdict::kQuiet;
    confirmation_z_ = retest_sum_ / std::sqrt(static_cast<double>(retest_count_));
    confirmation_p_ = normal_cdf(confirmation_z_);
    mean_log_deviation_ = retest_log_deviation_ / static_cast<double>(retest_count_);
    const bool confirmed = confirmation_p_ < confirmation_level_;
    reset();
    return confirmed ? Verdict::kConfirmed : Verdict::kCleared;
  }
  const int alarm = step_memories(standardized);
  if (alarm < 0) return Verdict::kQuiet;
  if (confirmation_level_ >= 1.0) {  // the alarms alone keep to the rate allowed
    confirmation_p_ = 0.0;
    mean_log_deviation_ = -std::numeric_limits<double>::infinity();  // no re-test: replace the most
    reset();
    return Verdict::kConfirmed;
  }
  retest_memory_ = alarm;
  retest_left_ = static_cast<int>(std::lround(alarm == 0 ? settings_.window_readings : settings_.slow_window_readings));
  retest_count_ = 0;
  retest_sum_ = retest_log_deviation_ = 0.0;
  return Verdict::kAlarm;
}

}  // namespace driftlab
