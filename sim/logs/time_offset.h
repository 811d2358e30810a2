// SPDX-License-Identifier: Apache-2.0
// The time offset between an estimate's clock and the truth's, estimated from
// the trajectories themselves (`driftlab score --estimate-offset S`): the δ
// in [−S, S] that, added to the estimate's stamps, minimizes the mean squared
// relative pose error over pose pairs kOffsetPairSpan_s apart against the
// truth interpolated on SE(2) at t + δ (the estimate aligned once as the score
// aligns it, which matters only for its scale). Relative motion, not
// position: an estimate's slow drift would otherwise pull the offset along
// the direction of travel; what shows an offset is the motion changing
// (starts, stops, turns). A grid over [−S, S] a truth period apart finds the
// basin (over 2000 pairs evenly spread), golden-section search refines it to
// 0.1 µs (over at most 100,000, so that a long trajectory costs no more).
//
// The interval: the same search on each of ten stretches of the estimate
// gives ten estimates; their spread, by Student's t with nine degrees of
// freedom, bounds the whole run's at 95% (the method of batch means: errors
// that drift slowly are correlated from pose to pose, so a least-squares
// standard error would claim far too narrow an interval). A stretch where the
// robot holds still says nothing of the offset and widens the interval: the
// interval is honest about it rather than narrow.
#pragma once

#include <cstddef>

#include "estimators/trajectory.h"
#include "estimators/trajectory_alignment.h"

namespace driftlab {

inline constexpr double kMostOffsetSearch_s = 3600.0;
inline constexpr std::size_t kOffsetStretches = 10;
inline constexpr double kOffsetPairSpan_s = 1.0;

struct TimeOffsetEstimate {
  double offset_s = 0.0;  // added to the estimate's stamps
  double low_s = 0.0, high_s = 0.0;  // its 95% interval
  std::size_t poses = 0;  // the estimate's poses it was found from (those whose t ± S the truth spans)
  double rms_relative_error = 0.0;  // of the pairs at the offset found: √(m² + rad²)
};

// Throws std::invalid_argument (the message says why, for the caller to put
// at its file) when S is not in (0, kMostOffsetSearch_s], when fewer than
// 10·kOffsetStretches of the estimate's poses lie where the truth spans
// t ± S, or when the truth does not move (no offset can be seen).
TimeOffsetEstimate estimate_time_offset(const Trajectory& truth, const Trajectory& estimate, double search_s,
                                        TrajectoryAlignment alignment);

}  // namespace driftlab
