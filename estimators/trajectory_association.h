// SPDX-License-Identifier: Apache-2.0
// Which estimated pose is scored against which true one, by their stamps, as
// evo associates two trajectories (evo.core.sync.associate_trajectories): each
// stamp of the shorter trajectory (the estimate's, when they are as long) is
// matched to the nearest stamp of the longer, the estimate's stamps shifted by
// `offset_s`, when they lie at most `max_difference_s` apart. Two stamps may
// match the same one of the other; a stamp with none is left unmatched.
#pragma once

#include <cstddef>
#include <vector>

namespace driftlab {

struct StampMatches {
  std::vector<std::size_t> truth;     // indices into the truth's stamps
  std::vector<std::size_t> estimate;  // and the estimate's, pair by pair, in the shorter trajectory's order
};

// Stamps in seconds, each list in time order (not checked here: the readers refuse
// stamps that go back).
StampMatches match_nearest_stamps(const std::vector<double>& truth_s, const std::vector<double>& estimate_s,
                                  double max_difference_s, double offset_s = 0.0);

}  // namespace driftlab
