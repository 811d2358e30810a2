// SPDX-License-Identifier: Apache-2.0
#include "estimators/sample_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimators/sine_table.h"

namespace driftlab {

CumulativeTable::CumulativeTable(const std::vector<double>& weights) {
  cumulative_.reserve(weights.size());
  double sum = 0.0;
  for (const double w : weights) {
    if (!(std::isfinite(w) && w >= 0.0)) throw std::invalid_argument("weights must be finite and >= 0");
    sum += w;
    cumulative_.push_back(sum);
  }
  if (cumulative_.empty() || !(sum > 0.0)) throw std::invalid_argument("weights must have a positive sum");
}

std::size_t CumulativeTable::pick(double u) const {
  const double target = u * total();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), target);
  return std::min(static_cast<std::size_t>(it - cumulative_.begin()), cumulative_.size() - 1);
}

SampleSet::SampleSet(std::vector<Pose2> poses)
    : poses_(std::move(poses)), weights_(poses_.size(), poses_.empty() ? 0.0 : 1.0 / static_cast<double>(poses_.size())) {}

SampleSet::SampleSet(std::vector<Pose2> poses, std::vector<double> weights)
    : poses_(std::move(poses)), weights_(std::move(weights)) {
  if (poses_.size() != weights_.size()) throw std::invalid_argument("a sample set needs one weight per pose");
}

void SampleSet::normalize() {
  double sum = 0.0;
  for (const double w : weights_) sum += w;
  if (!(sum > 0.0)) throw std::invalid_argument("cannot normalize weights that sum to zero");
  for (double& w : weights_) w /= sum;
}

Pose2 SampleSet::mean() const { return mean_sums(0, poses_.size()).mean(); }

SampleSet::MeanSums SampleSet::mean_sums(std::size_t first, std::size_t last) const {
  const SineTable& trig = SineTable::instance();
  MeanSums sums;
  for (std::size_t i = first; i < last; ++i) {
    const double w = weights_[i];
    sums.weight += w;
    sums.x += w * poses_[i].x_m;
    sums.y += w * poses_[i].y_m;
    double cos_theta, sin_theta;
    trig.sincos(poses_[i].theta_rad, &cos_theta, &sin_theta);  // within 3e-14 of std::sin and std::cos
    sums.sin += w * sin_theta;
    sums.cos += w * cos_theta;
  }
  return sums;
}

void SampleSet::MeanSums::add(const MeanSums& other) {
  weight += other.weight, x += other.x, y += other.y, sin += other.sin, cos += other.cos;
}

Pose2 SampleSet::MeanSums::mean() const { return {x / weight, y / weight, std::atan2(sin, cos)}; }

Eigen::Matrix3d SampleSet::covariance_about(const Pose2& m) const {
  return covariance_sums_about(m, 0, poses_.size()).covariance();
}

SampleSet::CovarianceSums SampleSet::covariance_sums_about(const Pose2& m, std::size_t first, std::size_t last) const {
  CovarianceSums sums;
  for (std::size_t i = first; i < last; ++i) {
    const double w = weights_[i];
    const Eigen::Vector3d d(poses_[i].x_m - m.x_m, poses_[i].y_m - m.y_m, wrap_angle(poses_[i].theta_rad - m.theta_rad));
    // d dᵀ first: its (i, j) and (j, i) are the same product, so the sum stays
    // exactly symmetric ((w d) dᵀ would round the two differently).
    const Eigen::Matrix3d outer = d * d.transpose();
    sums.outer += w * outer;
    sums.weight += w;
    sums.weight_sq += w * w;
  }
  return sums;
}

void SampleSet::CovarianceSums::add(const CovarianceSums& other) {
  outer += other.outer, weight += other.weight, weight_sq += other.weight_sq;
}

Eigen::Matrix3d SampleSet::CovarianceSums::covariance() const {
  const double unbiased_divisor = (weight * weight - weight_sq) / weight;
  return unbiased_divisor > 0.0 ? Eigen::Matrix3d(outer / unbiased_divisor) : Eigen::Matrix3d(outer / weight);
}

double SampleSet::effective_sample_size() const {
  double w_sum = 0.0, w_sq = 0.0;
  for (const double w : weights_) {
    w_sum += w;
    w_sq += w * w;
  }
  return w_sum * w_sum / w_sq;
}

SampleSet SampleSet::resample_importance(RandomStream& random) const {
  const CumulativeTable table(weights_);
  std::vector<Pose2> picked;
  picked.reserve(poses_.size());
  for (std::size_t i = 0; i < poses_.size(); ++i) picked.push_back(poses_[table.pick(random.uniform01())]);
  return SampleSet(std::move(picked));
}

SampleSet SampleSet::resample_systematic(RandomStream& random) const {
  SampleSet copy = *this;
  std::vector<Pose2> scratch;
  copy.resample_systematic_in_place(random, &scratch);
  return copy;
}

void SampleSet::resample_systematic_in_place(RandomStream& random, std::vector<Pose2>* scratch, std::size_t count) {
  double total = 0.0;
  for (const double w : weights_) {
    if (!(w >= 0.0) || !std::isfinite(w)) throw std::invalid_argument("resampling needs finite weights >= 0");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument("resampling needs a positive total weight");
  const std::size_t n = poses_.size(), picks = count > 0 ? count : n;
  const double step = total / static_cast<double>(picks);
  double pointer = random.uniform01() * step, cumulative = weights_[0];
  scratch->resize(picks);
  std::size_t j = 0;
  for (std::size_t i = 0; i < picks; ++i, pointer += step) {
    while (pointer >= cumulative && j + 1 < n) cumulative += weights_[++j];
    (*scratch)[i] = poses_[j];
  }
  poses_.swap(*scratch);
  weights_.assign(picks, 1.0 / static_cast<double>(picks));
}

std::vector<std::pair<double, double>> pick_joint(const ScalarSampleSet& x, const ScalarSampleSet& y,
                                                  std::size_t count, RandomStream& random) {
  const CumulativeTable x_table(x.weights), y_table(y.weights);
  if (x.values.size() != x.weights.size() || y.values.size() != y.weights.size()) {
    throw std::invalid_argument("a sample set needs one weight per value");
  }
  std::vector<std::pair<double, double>> joint;
  joint.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double xi = x.values[x_table.pick(random.uniform01())];
    joint.emplace_back(xi, y.values[y_table.pick(random.uniform01())]);
  }
  return joint;
}

}  // namespace driftlab
