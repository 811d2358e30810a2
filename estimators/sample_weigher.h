// SPDX-License-Identifier: Apache-2.0
// The sensor update of Markov localization (Eq 5-3/5-4) as the filter sees
// it: a reading multiplies each sample's weight by the reading's likelihood
// at that sample, p(s | x). A weigher does that for one sensor (the sonar's
// cone table, sonar_weigher.h; the laser's models, laser_weigher.h) and
// returns the sums the filter goes on with; prediction, normalization,
// resampling, KLD and recovery stay in the filter
// (monte_carlo_localization.h).
//
// The samples are cut into blocks of kSampleBlock on the filter's threads;
// each block's sums are added in block order, so the result is bit-identical
// for any thread count.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "estimators/laser_scan.h"
#include "estimators/parallel_blocks.h"
#include "estimators/pose2.h"
#include "estimators/sample_set.h"
#include "estimators/sampled_pose_settings.h"
#include "estimators/sonar_reading.h"

namespace driftlab {

// A reading's sums over a block of samples (prior weight w, likelihood p).
struct WeighingSums {
  double weight = 0.0;  // Σw·p
  // The consistency test's sums over the tested samples: Σw, Σw·(log p − its
  // expectation), Σw·(the variance of log p), and the weighted position
  // moments for the set's spread.
  double tested_weight = 0.0, tested_deviation = 0.0, tested_variance = 0.0;
  double tested_x = 0.0, tested_y = 0.0, tested_xx = 0.0, tested_yy = 0.0;

  void add(const WeighingSums& b) {
    weight += b.weight;
    tested_weight += b.tested_weight, tested_deviation += b.tested_deviation, tested_variance += b.tested_variance;
    tested_x += b.tested_x, tested_y += b.tested_y, tested_xx += b.tested_xx, tested_yy += b.tested_yy;
  }
};

// What the filter lends a weigher for one reading.
struct WeighingSet {
  SampleSet& samples;
  ParallelBlocks& parallel;
  Pose2 pending_motion;  // the odometry since the set last moved: a sample's pose now is sample ∘ this
  Pose2 odometry_now;    // the odometry's pose, in its own frame
  bool consistency_test = false;  // the filter's recovery test is armed: every test_stride-th sample feeds it
  std::size_t test_stride = 1;

  std::size_t blocks() const { return (samples.size() + kSampleBlock - 1) / kSampleBlock; }
  // One past block b's last sample (it starts at b · kSampleBlock).
  std::size_t block_end(std::size_t b) const { return std::min(samples.size(), (b + 1) * kSampleBlock); }
};

// What one reading did to the weights.
struct Weighing {
  enum class Outcome {
    kIgnored,   // not this weigher's sensor
    kRejected,  // a faulty reading (`rejection` says what kind), no evidence
    kSkipped,   // a sound reading that is no evidence now (a standing robot's scan)
    kWeighed,   // each weight w is now w·p (not normalized)
  };
  Outcome outcome = Outcome::kIgnored;
  const char* rejection = "";  // kRejected: the event the filter logs for the first such reading
  WeighingSums total;          // the blocks' sums, in block order
  // log of the reading's likelihood averaged over the set before it (the
  // augmented test's input), per beam for a scan.
  double log_mean_likelihood = 0.0;
  // Every sample lies where the reading says the robot cannot be (each one
  // inside a wall or outside the building once moved): being lost, not an underflow.
  bool none_possible = false;
};

class SampleWeigher {
 public:
  virtual ~SampleWeigher() = default;
  virtual Weighing weigh_sonar(const SonarReading& /*reading*/, const WeighingSet& /*set*/) { return {}; }
  virtual Weighing weigh_scan(const LaserScan& /*scan*/, const WeighingSet& /*set*/) { return {}; }
  // The rows of the table the weigher reads, in memory order, for a set kept
  // in that order (0: it reads nothing whose order matters), and the row of a
  // position (one past the last for a position outside the table, as
  // SonarConeTable::row_key).
  virtual std::uint32_t row_count() const { return 0; }
  virtual std::uint32_t row_key(double /*x_m*/, double /*y_m*/) const { return 0; }
};

}  // namespace driftlab
