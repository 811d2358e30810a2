// SPDX-License-Identifier: Apache-2.0
#include "sim/render/run_snapshot.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "estimators/sample_set.h"
#include "sim/model/png_codec.h"

namespace driftlab {

Snapshot OffscreenSnapshots::take(const EstimationSession& session, double t_s) {
  const EstimationSetup& setup = session.setup();
  const RunResult& result = session.result();
  const std::vector<std::unique_ptr<PoseEstimator>>& estimators = session.estimators();
  if (!renderer_) {
    renderer_ = std::make_unique<SnapshotRenderer>(setup.snapshot_options.width_px, setup.snapshot_options.height_px);
  }
  const auto start = std::chrono::steady_clock::now();
  SnapshotScene scene;
  scene.world = &setup.world;
  scene.robot_footprint_base = setup.robot.footprint_base();
  scene.title = setup.name + " (seed " + std::to_string(setup.seed) + ")";
  scene.t_s = t_s;
  if (!result.truth.empty()) {
    scene.truth = result.truth.back().pose;
    for (const TimedPose& sample : result.truth) scene.truth_trail.push_back(sample.pose);
  } else if (!estimators.empty()) {
    scene.truth = estimators.front()->pose_map_base();
  }
  // The most recent reading of each transducer, as cones.
  const std::size_t ring = setup.robot.sonars.size();
  for (std::size_t k = result.sonar.size() > ring ? result.sonar.size() - ring : 0; k < result.sonar.size(); ++k) {
    const SonarRecord& r = result.sonar[k];
    if (!std::isfinite(r.X_map_sonar.x_m)) continue;  // a replayed reading: where it was fired is not known
    scene.sonar.push_back({r.X_map_sonar, r.reading.range_m, r.kind, setup.sonar.cone_half_angle_rad});
  }
  if (!result.laser.empty() && setup.robot.laser && std::isfinite(result.laser.back().X_map_laser.x_m)) {
    const LaserScanRecord& r = result.laser.back();
    const LaserGeometry g = laser_geometry(setup.robot, setup.laser);
    for (std::size_t b = 0; b < r.scan.ranges_m.size(); ++b) {
      const double z = r.scan.ranges_m[b];
      if (!(z < g.range_max_m)) continue;
      const double a = r.X_map_laser.theta_rad + g.beam_angle_rad(static_cast<int>(b));
      const LaserReturnKind kind = b < r.kinds.size() ? r.kinds[b] : LaserReturnKind::kHit;
      scene.laser_points.push_back({Eigen::Vector2d(r.X_map_laser.x_m + z * std::cos(a), r.X_map_laser.y_m + z * std::sin(a)), kind});
    }
  }
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    SnapshotEstimate estimate;
    estimate.name = estimators[i]->name();
    estimate.pose = estimators[i]->pose_map_base();
    estimate.covariance = estimators[i]->covariance_map();
    if (const SampleSet* samples = estimators[i]->sample_set()) {
      estimate.samples = samples->poses();
      estimate.weights = samples->weights();
    }
    for (const TimedPose& sample : result.estimates[i].trajectory) estimate.trail.push_back(sample.pose);
    scene.estimates.push_back(std::move(estimate));
  }
  const RgbaImage image = renderer_->render(scene, setup.snapshot_options);
  Snapshot snapshot;
  snapshot.t_s = t_s;
  snapshot.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  snapshot.png = encode_png(image.width, image.height, 4, image.pixels.data());
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_t%06.1f.png", t_s);
  snapshot.file_name = name;
  return snapshot;
}

}  // namespace driftlab
