// SPDX-License-Identifier: Apache-2.0
#include "estimators/laser_likelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace driftlab {

namespace {
LaserModelSettings with_range(LaserModelSettings settings, const LaserGeometry& geometry) {
  if (!geometry.present) throw std::invalid_argument("laser likelihood: the robot has no laser");
  if (settings.max_beams < 1) throw std::invalid_argument("laser likelihood: max_beams must be >= 1");
  settings.beam.range_max_m = geometry.range_max_m;
  return settings;
}
}  // namespace

LaserLikelihood::LaserLikelihood(const Map2D& map, const LaserGeometry& geometry, const LaserModelSettings& settings)
    : geometry_(geometry), settings_(with_range(settings, geometry)), model_(settings_.beam), caster_(map) {
  if (settings_.model == LaserModelSettings::Model::kLikelihoodField) {
    // Past max_distance from the map's bounds every distance is capped: the
    // field needs no more margin than that to be exact everywhere.
    LikelihoodFieldSettings field = settings_.field;
    field.margin_m = field.max_distance_m + field.cell_m;
    field_ = std::make_unique<LikelihoodField>(map, settings_.beam, field);
    field_cell_m_ = field.cell_m;
  }
}

FieldScoreMoments LaserLikelihood::field_score_moments(double x_m, double y_m, double c, double s,
                                                       const LaserBeamModel& sensor) const {
  if (!field_) throw std::logic_error("laser likelihood: moments are the likelihood field's");
  FieldScoreMoments scan;
  const double range = sensor.parameters().range_max_m;
  for (const Beam& beam : beams_) {
    const Eigen::Vector2d direction(c * beam.cos_a - s * beam.sin_a, s * beam.cos_a + c * beam.sin_a);
    double t = 0.0;
    std::uint32_t segment = 0;
    const double z_true = caster_.first_hit({x_m, y_m}, direction, range, &t, &segment)
                              ? t
                              : std::numeric_limits<double>::infinity();
    const FieldScoreMoments one = field_beam_score_moments(*field_, field_cell_m_, sensor, x_m, y_m, direction.x(),
                                                           direction.y(), z_true, geometry_.range_min_m);
    scan.mean += one.mean, scan.variance += one.variance;
  }
  return scan;
}

bool LaserLikelihood::set_scan(const LaserScan& scan) {
  beams_.clear();
  beam_u_m_.clear(), beam_v_m_.clear();
  if (static_cast<int>(scan.ranges_m.size()) != geometry_.beams) return false;
  const int n = geometry_.beams, wanted = std::min(n, settings_.max_beams);
  const bool field = settings_.model == LaserModelSettings::Model::kLikelihoodField;
  // Evenly spread: beam k·(n−1)/(wanted−1), the first and the last among them.
  for (int k = 0; k < wanted; ++k) {
    const int b = wanted > 1 ? static_cast<int>(std::lround(static_cast<double>(k) * (n - 1) / (wanted - 1))) : n / 2;
    const double z = scan.ranges_m[static_cast<std::size_t>(b)];
    if (!std::isfinite(z) || z < geometry_.range_min_m) continue;
    if (field && z >= geometry_.range_max_m) continue;
    const double a = geometry_.beam_angle_rad(b);
    const double range = std::min(z, geometry_.range_max_m);
    beams_.push_back({range * std::cos(a), range * std::sin(a), std::cos(a), std::sin(a), range});
    beam_u_m_.push_back(beams_.back().u_m), beam_v_m_.push_back(beams_.back().v_m);
  }
  return true;
}

void LaserLikelihood::use_simd_path(SimdPath path) {
  require_simd_path(path, "laser likelihood");
  simd_path_ = path;
}

void LaserLikelihood::log_likelihoods(const ScannerPoses& poses, double* sums) const {
  if (field_) {
    sum_field_log_likelihoods(field_->lookup(), {beam_u_m_.data(), beam_v_m_.data(), beams_.size()}, poses, sums,
                              simd_path_);
    return;
  }
  for (std::size_t i = 0; i < poses.count; ++i) {
    sums[i] = log_likelihood(poses.x_m[i], poses.y_m[i], poses.cos_theta[i], poses.sin_theta[i]);
  }
}

double LaserLikelihood::log_likelihood(double x_m, double y_m, double c, double s) const {
  double sum = 0.0;
  if (field_) {
    // One pose: the batch's plain loop.
    log_likelihoods({&x_m, &y_m, &c, &s, 1}, &sum);
    return sum;
  }
  for (const Beam& beam : beams_) {
    const Eigen::Vector2d direction(c * beam.cos_a - s * beam.sin_a, s * beam.cos_a + c * beam.sin_a);
    double t = 0.0;
    std::uint32_t segment = 0;
    const double z_true = caster_.first_hit({x_m, y_m}, direction, geometry_.range_max_m, &t, &segment)
                              ? t
                              : std::numeric_limits<double>::infinity();
    sum += std::log(model_.likelihood(beam.range_m, z_true));
  }
  return sum;
}

}  // namespace driftlab
