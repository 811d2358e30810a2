// SPDX-License-Identifier: Apache-2.0
// Weighted sample sets of poses (§3, §5.2): ⟨(x, y, θ), p⟩ tuples with their
// mean and covariance, picking by likelihood through a cumulative table
// (Eq 5-6), importance resampling (Eq 5-5) and an O(N) systematic resampler.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimators/pose2.h"
#include "estimators/random_stream.h"

namespace driftlab {

// The cumulative distribution of a list of weights (Eq 5-6), searched by
// bisection: pick(u) is the first index whose cumulative weight exceeds u·total.
class CumulativeTable {
 public:
  // Weights must be finite and ≥ 0 with a positive sum (std::invalid_argument otherwise).
  explicit CumulativeTable(const std::vector<double>& weights);
  std::size_t pick(double u) const;
  double total() const { return cumulative_.back(); }

 private:
  std::vector<double> cumulative_;
};

class SampleSet {
 public:
  SampleSet() = default;
  // Equal weights 1/N.
  explicit SampleSet(std::vector<Pose2> poses);
  SampleSet(std::vector<Pose2> poses, std::vector<double> weights);

  std::size_t size() const { return poses_.size(); }
  const std::vector<Pose2>& poses() const { return poses_; }
  std::vector<Pose2>& mutable_poses() { return poses_; }
  const std::vector<double>& weights() const { return weights_; }
  std::vector<double>& mutable_weights() { return weights_; }

  // Scales the weights to sum to one.
  void normalize();
  // Weighted mean; θ is the circular mean atan2(Σw·sinθ, Σw·cosθ).
  Pose2 mean() const;
  // Weighted covariance of (x, y, θ) about the mean, θ deviations wrapped; with
  // the unbiased divisor (Σw)² − Σw² over Σw, which is n − 1 for equal weights (Eq 1-6).
  Eigen::Matrix3d covariance() const { return covariance_about(mean()); }
  // The same about a mean already computed.
  Eigen::Matrix3d covariance_about(const Pose2& mean) const;
  // The weighted sums behind mean() and covariance_about() over samples
  // [first, last): a caller sums blocks of the set on several threads and
  // adds the blocks' sums in block order (the whole set's are the same
  // functions over one block).
  struct MeanSums {
    double weight = 0.0, x = 0.0, y = 0.0, sin = 0.0, cos = 0.0;
    void add(const MeanSums& other);
    Pose2 mean() const;
  };
  MeanSums mean_sums(std::size_t first, std::size_t last) const;
  struct CovarianceSums {
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();  // Σw·d dᵀ
    double weight = 0.0, weight_sq = 0.0;
    void add(const CovarianceSums& other);
    Eigen::Matrix3d covariance() const;
  };
  CovarianceSums covariance_sums_about(const Pose2& mean, std::size_t first, std::size_t last) const;
  // (Σw)²/Σw²: N for equal weights, 1 when one sample holds all the weight.
  double effective_sample_size() const;

  // Eq 5-5: N independent picks by likelihood, each given weight 1/N.
  SampleSet resample_importance(RandomStream& random) const;
  // Low-variance resampling: one uniform offset, N evenly spaced pointers, O(N).
  SampleSet resample_systematic(RandomStream& random) const;
  // The same, in place: the picks go to `scratch`, which then swaps with the
  // poses, so a filter resampling every few readings allocates nothing and
  // holds two pose arrays, not two sets and a cumulative table. `count`
  // picks (0: as many as there are samples).
  void resample_systematic_in_place(RandomStream& random, std::vector<Pose2>* scratch, std::size_t count = 0);

 private:
  std::vector<Pose2> poses_;
  std::vector<double> weights_;
};

// A weighted set of scalar samples, for §3.2's picking from independent variables.
struct ScalarSampleSet {
  std::vector<double> values;
  std::vector<double> weights;
};

// §3.2: the joint set of two independent variables, picking from each on its own.
std::vector<std::pair<double, double>> pick_joint(const ScalarSampleSet& x, const ScalarSampleSet& y,
                                                  std::size_t count, RandomStream& random);

}  // namespace driftlab
