// SPDX-License-Identifier: Apache-2.0
#include "estimators/trajectory_association.h"

#include <algorithm>
#include <cmath>

namespace driftlab {

namespace {

// The index of the stamp in `sorted` nearest to t (the earlier of two as near).
std::size_t nearest(const std::vector<double>& sorted, double t) {
  const auto after = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (after == sorted.begin()) return 0;
  if (after == sorted.end()) return sorted.size() - 1;
  const std::size_t j = static_cast<std::size_t>(after - sorted.begin());
  return t - sorted[j - 1] <= sorted[j] - t ? j - 1 : j;
}

}  // namespace

StampMatches match_nearest_stamps(const std::vector<double>& truth_s, const std::vector<double>& estimate_s,
                                  double max_difference_s, double offset_s) {
  StampMatches out;
  if (truth_s.empty() || estimate_s.empty()) return out;
  if (truth_s.size() >= estimate_s.size()) {
    // The estimate is the shorter (or as long): each of its stamps looks for
    // the nearest true one, the truth shifted back by the offset (as evo does).
    std::vector<double> shifted(truth_s);
    for (double& t : shifted) t -= offset_s;
    for (std::size_t i = 0; i < estimate_s.size(); ++i) {
      const std::size_t j = nearest(shifted, estimate_s[i]);
      if (std::abs(shifted[j] - estimate_s[i]) <= max_difference_s) out.truth.push_back(j), out.estimate.push_back(i);
    }
    return out;
  }
  // The truth is the shorter: each true stamp looks for the nearest shifted estimate stamp.
  std::vector<double> shifted(estimate_s);
  for (double& t : shifted) t += offset_s;
  for (std::size_t j = 0; j < truth_s.size(); ++j) {
    const std::size_t i = nearest(shifted, truth_s[j]);
    if (std::abs(shifted[i] - truth_s[j]) <= max_difference_s) out.truth.push_back(j), out.estimate.push_back(i);
  }
  return out;
}

}  // namespace driftlab
