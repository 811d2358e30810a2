// SPDX-License-Identifier: Apache-2.0
#include "sim/logs/time_offset.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/statistics.h"
#include "sim/logs/log_text.h"
#include "sim/logs/truth_log.h"

namespace driftlab {

namespace {

constexpr std::size_t kMostGridOffsets = 2001;
constexpr std::size_t kGridPoses = 2000;       // pairs a grid's error is taken over, evenly strided
constexpr std::size_t kRefinePairs = 100000;   // and the search's: the whole run's (a tenth of it a stretch's)
constexpr double kOffsetTolerance_s = 1e-7;    // golden-section search stops here: far below any clock's jitter

// The truth interpolated on SE(2) as interpolate_truth does (a logged pose at
// its own stamp, bit for bit; gaps bridged), at stamps that never decrease
// and lie inside the truth's span.
struct TruthCursor {
  const Trajectory& truth;
  std::size_t after = 0;  // the first sample at or after the last stamp asked

  Pose2 pose_at(double t_s) {
    // A few steps on, else a search of the rest: a strided walk skips much of the truth.
    for (int step = 0; step < 8 && truth[after].t_s < t_s; ++step) ++after;
    if (truth[after].t_s < t_s) {
      after = static_cast<std::size_t>(std::lower_bound(truth.begin() + static_cast<std::ptrdiff_t>(after), truth.end(), t_s,
                                                        [](const TimedPose& p, double t) { return p.t_s < t; }) -
                                       truth.begin());
    }
    if (truth[after].t_s == t_s || after == 0) return truth[after].pose;
    return interpolate_pose(truth[after - 1], truth[after], t_s);
  }
};

// The mean squared relative pose error, at offset δ, of the pose pairs (i, i + span)
// for i in [first, last) taken every `stride`: E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j), Q
// the truth at the estimate's stamps plus δ, P the estimate; |E's translation|²
// (m²) plus E's angle² (rad², a radian weighed as a metre).
struct OffsetError {
  const Trajectory& truth;
  const std::vector<Pose2>& estimate_motion;  // P_i⁻¹ P_(i + span), the estimate aligned
  const std::vector<double>& stamps_s;
  std::size_t span;

  double operator()(double offset_s, std::size_t first, std::size_t last, std::size_t stride) const {
    // The stamps asked for increase, so each end of the pairs walks the truth
    // with a cursor of its own instead of searching it.
    TruthCursor at_i{truth}, at_j{truth};
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = first; i < last; i += stride) {
      const Pose2 qi = at_i.pose_at(stamps_s[i] + offset_s), qj = at_j.pose_at(stamps_s[i + span] + offset_s);
      const Pose2 e = qi.between(qj).between(estimate_motion[i]);
      sum += e.x_m * e.x_m + e.y_m * e.y_m + e.theta_rad * e.theta_rad;
      ++count;
    }
    return sum / static_cast<double>(count);
  }
};

// The offset minimizing the error over [first, last): the best of the grid,
// then golden-section search between its neighbours.
double best_offset(const OffsetError& error, const std::vector<double>& grid, std::size_t first, std::size_t last,
                   std::size_t most_pairs) {
  const std::size_t stride = std::max<std::size_t>(1, (last - first) / kGridPoses);
  const std::size_t refine_stride = std::max<std::size_t>(1, (last - first) / most_pairs);
  std::size_t best = 0;
  double best_error = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const double e = error(grid[j], first, last, stride);
    if (e < best_error) best_error = e, best = j;
  }
  double a = grid[best == 0 ? 0 : best - 1], b = grid[std::min(best + 1, grid.size() - 1)];
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - golden * (b - a), d = a + golden * (b - a);
  double fc = error(c, first, last, refine_stride), fd = error(d, first, last, refine_stride);
  while (b - a > kOffsetTolerance_s) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - golden * (b - a);
      fc = error(c, first, last, refine_stride);
    } else {
      a = c, c = d, fc = fd;
      d = a + golden * (b - a);
      fd = error(d, first, last, refine_stride);
    }
  }
  return (a + b) / 2.0;
}

}  // namespace

TimeOffsetEstimate estimate_time_offset(const Trajectory& truth, const Trajectory& estimate, double search_s,
                                        TrajectoryAlignment alignment) {
  if (!(search_s > 0.0 && search_s <= kMostOffsetSearch_s)) {
    throw std::invalid_argument("the offset search must be in (0, " + shortest_text(kMostOffsetSearch_s) + "] s, got " +
                                shortest_text(search_s));
  }
  if (truth.size() < 2) throw std::invalid_argument("the truth holds fewer than two poses");
  // The estimate's poses whose t ± S the truth spans: the same poses at every offset tried.
  std::size_t first = 0, last = estimate.size();
  while (first < last && estimate[first].t_s - search_s < truth.front().t_s) ++first;
  while (last > first && estimate[last - 1].t_s + search_s > truth.back().t_s) --last;
  const std::size_t least = 10 * kOffsetStretches;
  if (last - first < least) {
    throw std::invalid_argument(std::to_string(last - first) + " of the estimate's poses lie where the truth spans t ± " +
                                shortest_text(search_s) + " s; " + std::to_string(least) +
                                " at least are needed to estimate the offset (search a smaller range, or give --offset)");
  }
  double path_m = 0.0;
  std::vector<double> periods_s;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    path_m += truth[i].pose.distance_to(truth[i - 1].pose);
    periods_s.push_back(truth[i].t_s - truth[i - 1].t_s);
  }
  if (path_m < 1e-6) throw std::invalid_argument("the truth does not move: no offset can be seen in it");
  std::nth_element(periods_s.begin(), periods_s.begin() + periods_s.size() / 2, periods_s.end());
  // The grid: a truth period apart (its median), at most kMostGridOffsets offsets.
  const double period_s = std::max(periods_s[periods_s.size() / 2], 2.0 * search_s / (kMostGridOffsets - 1));
  const std::size_t steps = static_cast<std::size_t>(std::ceil(2.0 * search_s / period_s));
  std::vector<double> grid;
  for (std::size_t j = 0; j <= steps; ++j) grid.push_back(-search_s + 2.0 * search_s * static_cast<double>(j) / steps);

  // The estimate aligned once, at no offset (only a scale matters to relative motion).
  std::vector<Pose2> at, aligned;
  std::vector<double> stamps_s, estimate_periods_s;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    stamps_s.push_back(estimate[i].t_s);
    aligned.push_back(estimate[i].pose);
    if (i > 0) estimate_periods_s.push_back(estimate[i].t_s - estimate[i - 1].t_s);
  }
  for (std::size_t i = first; i < last; ++i) {
    Pose2 pose;
    interpolate_truth(truth, estimate[i].t_s, std::numeric_limits<double>::infinity(), &pose);
    at.push_back(pose);
  }
  const Similarity2 a = align_trajectory(at, std::vector<Pose2>(aligned.begin() + first, aligned.begin() + last), alignment);
  for (Pose2& p : aligned) p = a.apply(p);
  std::nth_element(estimate_periods_s.begin(), estimate_periods_s.begin() + estimate_periods_s.size() / 2, estimate_periods_s.end());
  const double estimate_period_s = std::max(estimate_periods_s[estimate_periods_s.size() / 2], 1e-9);
  const std::size_t span = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(kOffsetPairSpan_s / estimate_period_s)), 1,
                                                   (last - first) / (2 * kOffsetStretches));
  const std::size_t pairs_end = last - span;  // i of the pairs (i, i + span)

  std::vector<Pose2> motion(pairs_end);
  for (std::size_t i = first; i < pairs_end; ++i) motion[i] = aligned[i].between(aligned[i + span]);
  const OffsetError error{truth, motion, stamps_s, span};
  TimeOffsetEstimate out;
  out.poses = last - first;
  out.offset_s = best_offset(error, grid, first, pairs_end, kRefinePairs);
  out.rms_relative_error = std::sqrt(error(out.offset_s, first, pairs_end, 1));
  // Batch means: the spread of the stretches' own offsets.
  std::vector<double> stretches;
  for (std::size_t k = 0; k < kOffsetStretches; ++k) {
    const std::size_t pairs = pairs_end - first;
    stretches.push_back(best_offset(error, grid, first + k * pairs / kOffsetStretches, first + (k + 1) * pairs / kOffsetStretches,
                                    kRefinePairs / kOffsetStretches));
  }
  double mean = 0.0, sq = 0.0;
  for (const double s : stretches) mean += s / kOffsetStretches;
  for (const double s : stretches) sq += (s - mean) * (s - mean);
  const double n = static_cast<double>(kOffsetStretches);
  const double half = student_t_quantile(0.975, n - 1.0) * std::sqrt(sq / (n - 1.0) / n);
  out.low_s = out.offset_s - half;
  out.high_s = out.offset_s + half;
  return out;
}

}  // namespace driftlab
