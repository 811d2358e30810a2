// SPDX-License-Identifier: Apache-2.0
// Markov localization's settings (monte_carlo_localization.h): the sensor
// that weighs the samples and its model, resampling, global starts, threads,
// KLD-adaptive counts and kidnapped-robot recovery.
#pragma once

#include <cstddef>
#include <optional>

#include "estimators/consistency_monitor.h"
#include "estimators/laser_model_settings.h"
#include "estimators/sample_clusters.h"
#include "estimators/sonar_model.h"

namespace driftlab {

struct MclSettings {
  // What weighs the samples: the sonar ring (the notes' §5.4 model and the
  // cone table) or the laser (laser_likelihood.h); the other sensor's readings are ignored.
  enum class Sensor { kSonar, kLaser };
  Sensor sensor = Sensor::kSonar;
  LaserModelSettings laser;
  SonarModelParameters sonar_model;  // the filter's own belief about its sonars
  double cone_half_angle_rad = 0.2617993877991494;
  int rays_per_cone = 7;
  double resample_ess_fraction = 0.5;
  // After each resampling, jitter the samples by a fraction of the
  // regularized filter's kernel (see resample_and_roughen): without it a set
  // that collapses onto the few samples near a pose loses the diversity to
  // find the true one. 0 turns it off.
  double roughening = 0.5;
  // Start from samples uniform over free space instead of the known start
  // (the constructor throws std::invalid_argument when the map has none).
  bool global = false;
  double clearance_m = 0.2;       // free space keeps the robot's centre this far from surfaces
  double map_cell_m = 0.1;        // the free-space grid and the cone table's cells
  double heading_step_rad = 0.08726646259971647;  // the cone table's headings (5°)
  // Threads that share the sensor update (0: one per core, at most 8; a
  // scenario's 0 counts the cores this process may use). The weights are
  // bit-identical for any count.
  int threads = 0;
  // Locate a chunk of samples' cone-table entries and prefetch them before
  // reading any, and keep the set in the table's cell order (false: one at
  // a time, in the order resampling leaves them, as the bench's baseline).
  bool prefetch = true;
  bool cell_order = true;
  // KLD-adaptive sample counts (Fox 2003), as AMCL: at each resampling,
  // samples are drawn (by likelihood, one at a time) until their number
  // reaches kld_sample_count() of the bins they occupy, between min_count
  // and max_count. The set starts at max_count; a recovery refills it to
  // max_count before it replaces samples.
  struct Kld {
    bool enabled = false;
    std::size_t min_count = 500;
    std::size_t max_count = 10000;
    double epsilon = 0.01;  // the bound on the KL divergence (AMCL's kld_err)
    double delta = 0.01;    // ... which holds with probability 1 − δ
    PoseBins bins;          // 0.5 m and 10°, as AMCL
  };
  Kld kld;
  // Kidnapped-robot recovery: replace samples by free-space ones when the
  // readings say the set is lost.
  enum class RecoveryMethod { kNone, kConsistencyTest, kAugmentedMcl };
  RecoveryMethod recovery = RecoveryMethod::kNone;
  // kConsistencyTest (consistency_monitor.h): alarms re-tested on fresh
  // readings; a confirmed one replaces up to `recovery_injected_share` of
  // the set, that share times the evidence past the bound.
  ConsistencyMonitorSettings recovery_test;
  double recovery_injected_share = 1.0;
  double recovery_spread_m = 1.0;  // tested only while the samples' position spread (RMS) is under this
  // On the laser, the model of the ranges whose field-score moments the test
  // expects (laser_field_moments.h): the laser model's own (laser.beam) when
  // absent, whose σ a filter may widen for the field beyond the sensor's.
  std::optional<LaserBeamModelParameters> laser_test_sensor;
  // kAugmentedMcl (Table 8.3): averages of the readings' likelihood; lost
  // when w_fast/w_slow falls below the threshold (Table 8.3 uses 1).
  double recovery_alpha_slow = 0.001;
  double recovery_alpha_fast = 0.1;
  double recovery_ratio_threshold = 0.5;
};

}  // namespace driftlab
