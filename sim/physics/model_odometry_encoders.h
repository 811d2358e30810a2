// SPDX-License-Identifier: Apache-2.0
// Encoders whose odometry errs exactly as the notes' model says (§1.4, Eq
// 1-8), for checking a fit against errors known in advance: each sample's
// ticks come from the base's true motion since the previous sample (Δs along
// the mean heading, Δθ), with errors drawn from the model, range N(0, kR·|Δs|)
// and heading N(0, kθ·|Δθ| + kD·|Δs|), and a systematic error that the
// correction `systematic` undoes (the odometry reports Δs/c_s and
// (Δθ − δ·Δs)/c_θ); each wheel's rolled distance through the nominal geometry
// is then counted in whole ticks. The wheels' own slip and rolling radius
// leave no mark on these counts (the controller still steers by them).
#pragma once

#include <cstdint>

#include "estimators/diff_drive_geometry.h"
#include "estimators/encoder_reading.h"
#include "estimators/odometry_error_model.h"
#include "estimators/pose2.h"
#include "estimators/random_stream.h"

namespace driftlab {

struct ModelOdometrySettings {
  OdometryErrorModel error_model;
  OdometryCorrection systematic;  // the correction that would undo the systematic error
};

class ModelOdometryEncoders {
 public:
  ModelOdometryEncoders(const DiffDriveGeometry& nominal, const ModelOdometrySettings& settings,
                        const Pose2& X_map_base_start, RandomStream random);

  EncoderReading sample(double t_s, const Pose2& X_map_base_true);

 private:
  DiffDriveGeometry nominal_;
  ModelOdometrySettings settings_;
  Pose2 last_;
  RandomStream random_;
  double count_[2] = {0.0, 0.0};
};

}  // namespace driftlab
