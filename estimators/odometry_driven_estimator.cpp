// SPDX-License-Identifier: Apache-2.0
#include "estimators/odometry_driven_estimator.h"

#include <utility>

namespace driftlab {

OdometryDrivenEstimator::OdometryDrivenEstimator(std::string name, DiffDriveGeometry geometry,
                                                 OdometryCorrection correction)
    : name_(std::move(name)), geometry_(geometry), correction_(correction) {}

void OdometryDrivenEstimator::on_encoder(const EncoderReading& reading) {
  if (previous_) on_increment(wheel_increment(geometry_, *previous_, reading, correction_));  // Eq 1.1
  previous_ = reading;
}

void OdometryDrivenEstimator::on_odometry(double /*t_s*/, const OdometryIncrement& raw) {
  on_increment(corrected_increment(raw, correction_));
}

}  // namespace driftlab
