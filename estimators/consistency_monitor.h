// SPDX-License-Identifier: Apache-2.0
// The recovery test of Markov localization, in the manner of a Kalman
// filter's innovation test: each reading's log-likelihood at the samples,
// standardized against the mean and variance the sonar model predicts for
// it there, clipped at ±2.5 (a sonar's log-likelihood has a long lower
// tail: one false positive must not read as a kidnapping), and summed with
// exponential forgetting over two memories, about 32 readings (a sudden
// loss) and about 512 (a few sonars out of place, turn after turn, as in a
// look-alike room). Far below zero, the readings are worse than the belief
// allows: the robot is not where the samples are.
//
// An alarm of either memory is re-tested before anything is replaced: the
// memory's own number of fresh readings, summed alone, must lie below the
// confirmation bound too. Under a right belief the fresh readings are
// independent of those that raised the alarm, so confirmed alarms come at
// the alarm rate times the confirmation's level; that level is set from the
// rate of confirmed false alarms allowed per hour of readings
// (`false_alarms_per_hour`), so a threshold does not depend on how long a
// run is. The alarm rate itself is measured when the monitor is made: its
// own first stage run over two million seeded standard-normal readings
// (about 20 ms, within ±3%). A crossing-rate formula, Φ(−z) − Φ₂(−z, −z; ρ)
// per reading, counts the sum's every dip below the bound and overstates
// the alarms of a monitor that re-tests and restarts after each by 4 times.
#pragma once

#include <array>
#include <cstddef>

namespace driftlab {

struct ConsistencyMonitorSettings {
  double window_readings = 32.0;         // two turns of a 16-sonar ring
  double z = 3.09;                       // one-sided 0.1%
  double slow_window_readings = 512.0;   // and a longer memory, 32 turns
  double slow_z = 2.33;                  // one-sided 1%
  double false_alarms_per_hour = 0.1;    // confirmed alarms allowed under a right belief
  double readings_per_second = 25.0;     // the sonar ring's rate (one reading a 40 ms slot)
};

class ConsistencyMonitor {
 public:
  enum class Verdict {
    kQuiet,      // nothing, or a re-test still gathering readings
    kAlarm,      // a memory fell below its bound: the re-test starts
    kConfirmed,  // the re-test agreed: the set is lost
    kCleared,    // the re-test disagreed: a false alarm
  };
  explicit ConsistencyMonitor(const ConsistencyMonitorSettings& settings);

  // One reading's deviation of log p from its expectation and the variance
  // of log p there (both at the samples, weighted).
  Verdict add(double deviation, double variance);
  // Forget everything (the set was replaced, or is spread out).
  void reset();

  // What the last alarm and re-test found.
  double alarm_z() const { return alarm_z_; }
  double confirmation_z() const { return confirmation_z_; }
  // The re-test's one-sided p-value, and the level it must fall below.
  double confirmation_p() const { return confirmation_p_; }
  double confirmation_level() const { return confirmation_level_; }
  // How much worse than expected the re-test's readings scored: 1 − exp(D̄)
  // for their mean deviation D̄ of log p (nats, each clipped as above), in
  // [0, 1]; the share of samples the evidence asks to replace, as augmented
  // MCL's 1 − w_fast/w_slow (the readings' likelihood against the usual).
  double evidence() const;
  // Alarms per hour under a right belief, before the re-test.
  double alarms_per_hour() const { return alarms_per_hour_; }

  // The first stage's alarms per reading under a right belief: the monitor's
  // own first stage (re-tests skipped, then a restart) over `readings`
  // seeded standard-normal readings.
  static double simulated_alarms_per_reading(const ConsistencyMonitorSettings& settings, long readings);
  // The constructor's calibration (2 million such readings, tens of
  // milliseconds) is made once per process for each set of windows and
  // bounds, and remembered: the same value, bit for bit. This forgets them
  // all, for a caller that times a constructor.
  static void forget_calibrations();

 private:
  // One reading into both memories: the memory that alarms first, or −1.
  int step_memories(double standardized);

  ConsistencyMonitorSettings settings_;
  double confirmation_level_ = 1.0;
  double alarms_per_hour_ = 0.0;
  std::array<double, 2> sum_{}, variance_{};  // the two memories
  int readings_ = 0;
  // The re-test: which memory raised it, the readings it still needs, their sum.
  int retest_memory_ = -1;
  int retest_left_ = 0;
  int retest_count_ = 0;
  double retest_sum_ = 0.0;
  double retest_log_deviation_ = 0.0;  // Σ of the clipped deviations, in nats
  double alarm_z_ = 0.0, confirmation_z_ = 0.0, confirmation_p_ = 1.0, mean_log_deviation_ = 0.0;
};

}  // namespace driftlab
