// SPDX-License-Identifier: Apache-2.0
// Off-screen snapshots of a run, rendered with OSMesa (no display, no GPU):
// a top-down view of the world (floor surfaces by kind, walls, boxes,
// artifacts with labels, a metre grid and scale bar, the simulated time), the
// robot's footprint and heading at ground truth, each estimate in its own
// colour with a legend, the 95% ellipse of each covariance, the sample cloud
// of each sampled estimator (shade by weight) and the trails of truth and
// estimates. The robot view follows the notes' LPS display (§6.1.1): centred
// on the robot, its x axis up and y to the left. Owns its GL context; not
// copyable. Only a run that asks for snapshots creates one.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimators/pose2.h"
#include "estimators/laser_beam_model.h"
#include "estimators/map2d.h"
#include "estimators/sonar_model.h"
#include "sim/render/rgba_image.h"
#include "sim/session/snapshot_settings.h"
#include "sim/model/robot_description.h"
#include "sim/model/world_description.h"

namespace driftlab {

struct SnapshotEstimate {
  std::string name;
  Pose2 pose;
  std::optional<Eigen::Matrix3d> covariance;
  std::vector<Pose2> samples;  // sampled estimators
  std::vector<double> weights;
  std::vector<Pose2> trail;
};

struct SnapshotSonar {
  Pose2 X_map_sonar;
  double range_m = 0.0;
  SonarReturnKind kind = SonarReturnKind::kMaxRange;
  double half_angle_rad = 0.0;
};

struct SnapshotScene {
  const WorldDescription* world = nullptr;
  std::vector<Eigen::Vector2d> robot_footprint_base;  // polygon in base_link, m
  std::string title;
  double t_s = 0.0;
  Pose2 truth;
  std::vector<Pose2> truth_trail;
  std::vector<SnapshotEstimate> estimates;
  std::vector<SnapshotSonar> sonar;  // the latest readings, drawn as cones
  // The latest laser scan, each beam's endpoint in the map frame with what
  // made it (beams that returned nothing are left out).
  std::vector<std::pair<Eigen::Vector2d, LaserReturnKind>> laser_points;
};

// A row of a snapshot's legend: a mark (drawn at the row's left, as the
// picture draws it) and its words.
struct SnapshotLegendRow {
  enum class Mark { kLine, kWideLine, kSwatch, kDots, kCone, kDiamond } mark;
  Rgba colour;
  unsigned short stipple = 0xFFFF;  // GL line stipple of a line mark
  std::string words;
};
// The legend of a scene: a row for every kind of mark the picture holds (the
// truth, each estimate's arrow, trail, ellipse and samples, the sonar cones
// by what returned each echo, the floor's surfaces, doors and artifacts).
std::vector<SnapshotLegendRow> snapshot_legend(const SnapshotScene& scene);

class SnapshotRenderer {
 public:
  // Creates an OSMesa context of the given size; throws std::runtime_error.
  SnapshotRenderer(int width_px, int height_px);
  ~SnapshotRenderer();
  SnapshotRenderer(const SnapshotRenderer&) = delete;
  SnapshotRenderer& operator=(const SnapshotRenderer&) = delete;

  // Renders a scene at the renderer's size (options' size is ignored).
  RgbaImage render(const SnapshotScene& scene, const SnapshotOptions& options);
  // Where a map-frame point fell in the last render, in pixels (x right, y down).
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& p_map) const;
  double pixels_per_metre() const { return scale_; }

 private:
  // The map → pixel transform for this scene: the robot-centred view, or
  // the whole map (its walls, floor regions and the truth's trail) fitted.
  void set_projection(const SnapshotScene& scene, const SnapshotOptions& options, const Map2D& map);
  void vertex(const Eigen::Vector2d& p_map) const;  // glVertex of a map-frame point
  // One drawing layer each, in the order render() draws them.
  void draw_floor(const WorldDescription& world) const;
  void draw_unknown(const Map2D& map) const;
  void draw_grid() const;
  void draw_walls(const Map2D& map) const;
  void draw_artifacts(const WorldDescription& world) const;
  void draw_trails(const SnapshotScene& scene) const;
  void draw_sonar(const SnapshotScene& scene) const;
  void draw_laser(const SnapshotScene& scene) const;
  void draw_samples(const SnapshotScene& scene) const;
  void draw_robot(const SnapshotScene& scene) const;
  void draw_estimates(const SnapshotScene& scene) const;
  void draw_legend(const std::vector<SnapshotLegendRow>& legend) const;
  void draw_scale_bar() const;
  // The frame read back (OSMesa's rows run bottom-up), with its text drawn on.
  RgbaImage read_back_and_label(const SnapshotScene& scene, const SnapshotOptions& options,
                                const std::vector<SnapshotLegendRow>& legend);

  struct Context;
  std::unique_ptr<Context> context_;
  int width_, height_;
  // Map → pixel: p_px = offset + scale·rotation·p_map.
  Eigen::Matrix2d rotation_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d offset_ = Eigen::Vector2d::Zero();
  double scale_ = 1.0;
};

// The colour the renderer gives estimate i (also used in legends and plots).
Rgba estimate_colour(std::size_t index);
inline constexpr Rgba kWallColour{70, 70, 78, 255};
inline constexpr Rgba kTruthColour{20, 20, 20, 255};

}  // namespace driftlab
