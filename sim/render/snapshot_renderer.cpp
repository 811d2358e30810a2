// SPDX-License-Identifier: Apache-2.0
#include "sim/render/snapshot_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "estimators/gaussian_pose.h"
#include "sim/render/osmesa_library.h"
#include "sim/render/text_rasterizer.h"
#include "sim/model/world_map.h"

namespace driftlab {

namespace {

// The GL calls below, by the names GL gives them, through the library
// loaded on first use (osmesa_library.h): unqualified, they find these
// before GL's own declarations (their arguments are numbers, so no other
// lookup finds those), and this file links none of OSMesa. The OSMesa calls,
// whose context argument would find GL's own too, name the library.
void glBegin(GLenum mode) { osmesa_library().Begin(mode); }
void glEnd() { osmesa_library().End(); }
void glVertex2d(GLdouble x, GLdouble y) { osmesa_library().Vertex2d(x, y); }
void glColor4ub(GLubyte r, GLubyte g, GLubyte b, GLubyte a) { osmesa_library().Color4ub(r, g, b, a); }
void glLineWidth(GLfloat width) { osmesa_library().LineWidth(width); }
void glPointSize(GLfloat size) { osmesa_library().PointSize(size); }
void glLineStipple(GLint factor, GLushort pattern) { osmesa_library().LineStipple(factor, pattern); }
void glEnable(GLenum capability) { osmesa_library().Enable(capability); }
void glDisable(GLenum capability) { osmesa_library().Disable(capability); }
void glBlendFunc(GLenum source, GLenum destination) { osmesa_library().BlendFunc(source, destination); }
void glMatrixMode(GLenum mode) { osmesa_library().MatrixMode(mode); }
void glLoadIdentity() { osmesa_library().LoadIdentity(); }
void glOrtho(GLdouble l, GLdouble r, GLdouble b, GLdouble t, GLdouble n, GLdouble f) { osmesa_library().Ortho(l, r, b, t, n, f); }
void glViewport(GLint x, GLint y, GLsizei width, GLsizei height) { osmesa_library().Viewport(x, y, width, height); }
void glClearColor(GLfloat r, GLfloat g, GLfloat b, GLfloat a) { osmesa_library().ClearColor(r, g, b, a); }
void glClear(GLbitfield mask) { osmesa_library().Clear(mask); }
void glFinish() { osmesa_library().Finish(); }

}  // namespace

struct SnapshotRenderer::Context {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> buffer;
  TextRasterizer text{kDefaultFontPath, 14};
  TextRasterizer small_text{kDefaultFontPath, 11};
};

Rgba estimate_colour(std::size_t index) {
  static const Rgba kPalette[] = {{214, 39, 40, 255},  {31, 119, 180, 255}, {44, 160, 44, 255},
                                  {255, 127, 14, 255}, {148, 103, 189, 255}, {23, 190, 207, 255}};
  return kPalette[index % (sizeof kPalette / sizeof kPalette[0])];
}

namespace {

constexpr Rgba kTruthTrailColour{130, 130, 130, 255};
constexpr Rgba kSonarDirectColour{40, 160, 70, 255};
constexpr Rgba kSonarMultiColour{230, 140, 20, 255};
constexpr Rgba kSonarFalseColour{220, 40, 40, 255};
constexpr Rgba kSonarMaxColour{120, 120, 120, 255};
constexpr Rgba kDoorColour{196, 120, 40, 255};
constexpr Rgba kArtifactColour{90, 120, 160, 255};

Rgba surface_colour(const std::string& name, std::size_t index) {
  if (name.find("carpet") != std::string::npos || name.find("rug") != std::string::npos) return {222, 208, 232, 255};
  if (name.find("wax") != std::string::npos || name.find("ice") != std::string::npos) return {204, 228, 246, 255};
  if (index == 0 || name.find("tile") != std::string::npos) return {244, 241, 232, 255};
  static const Rgba kOthers[] = {{230, 236, 214, 255}, {240, 222, 210, 255}, {216, 232, 232, 255}};
  return kOthers[index % 3];
}

void colour(Rgba c, double alpha = 1.0) { glColor4ub(c.r, c.g, c.b, static_cast<GLubyte>(c.a * alpha)); }

// Estimate i's trail pattern (GL line stipple): estimates that overlap stay
// apart where their colours do not (print, colour-blind readers).
GLushort estimate_stipple(std::size_t index) {
  static const GLushort kPatterns[] = {0xFFFF, 0x0F0F, 0xFF18, 0x3333, 0xFFF0, 0xE4E4};
  return kPatterns[index % (sizeof kPatterns / sizeof kPatterns[0])];
}


std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

}  // namespace

std::vector<SnapshotLegendRow> snapshot_legend(const SnapshotScene& scene) {
  const WorldDescription& world = *scene.world;
  // The legend explains every kind of mark on this picture: the truth, each
  // estimate (arrow, trail, ellipse, samples), the sonar cones by what
  // returned each echo, the floor's surfaces, doors and other artifacts.
  std::vector<SnapshotLegendRow> legend;
  legend.push_back({SnapshotLegendRow::Mark::kWideLine, kTruthTrailColour, 0xFFFF, "truth: trail; robot outline and heading"});
  for (std::size_t i = 0; i < scene.estimates.size(); ++i) {
    const SnapshotEstimate& e = scene.estimates[i];
    std::string words = e.name + ": arrow, trail";
    if (e.covariance) words += ", 95% ellipse";
    legend.push_back({SnapshotLegendRow::Mark::kLine, estimate_colour(i), estimate_stipple(i), words});
    if (!e.samples.empty()) {
      legend.push_back({SnapshotLegendRow::Mark::kDots, estimate_colour(i), 0xFFFF, e.name + ": " + std::to_string(e.samples.size()) + (e.samples.size() == 1 ? " sample" : " samples") + ", darker = heavier"});
    }
  }
  if (!scene.sonar.empty()) {
    legend.push_back({SnapshotLegendRow::Mark::kCone, kSonarDirectColour, 0xFFFF, "sonar: direct echo"});
    legend.push_back({SnapshotLegendRow::Mark::kCone, kSonarMultiColour, 0xFFFF, "sonar: multi-reflection"});
    legend.push_back({SnapshotLegendRow::Mark::kCone, kSonarFalseColour, 0xFFFF, "sonar: false positive or random"});
    legend.push_back({SnapshotLegendRow::Mark::kCone, kSonarMaxColour, 0xFFFF, "sonar: no echo (max range)"});
  }
  if (!scene.laser_points.empty()) {
    legend.push_back({SnapshotLegendRow::Mark::kDots, kSonarDirectColour, 0xFFFF, "laser: the latest scan's hits"});
    legend.push_back({SnapshotLegendRow::Mark::kDots, kSonarFalseColour, 0xFFFF, "laser: short or random readings"});
  }
  {
    std::vector<std::size_t> shown{world.floor_surface_index};
    for (const FloorRegion& region : world.floor_regions) {
      if (std::find(shown.begin(), shown.end(), region.surface_index) == shown.end()) shown.push_back(region.surface_index);
    }
    for (const std::size_t index : shown) {
      const Surface& surface = world.surfaces[index];
      legend.push_back({SnapshotLegendRow::Mark::kSwatch, surface_colour(surface.name, index == world.floor_surface_index ? 0 : index),
                        0xFFFF, "floor: " + surface.name + format(", friction %.2f", surface.friction)});
    }
  }
  const bool doors = std::any_of(world.artifacts.begin(), world.artifacts.end(),
                                 [](const Artifact& a) { return a.kind == ArtifactKind::kDoor; });
  if (doors) legend.push_back({SnapshotLegendRow::Mark::kLine, kDoorColour, 0xFFFF, "door"});
  const bool points = std::any_of(world.artifacts.begin(), world.artifacts.end(), [](const Artifact& a) {
    return a.kind == ArtifactKind::kPoint || a.kind == ArtifactKind::kJunction;
  });
  if (points) legend.push_back({SnapshotLegendRow::Mark::kDiamond, kArtifactColour, 0xFFFF, "point or junction artifact"});
  return legend;
}

SnapshotRenderer::SnapshotRenderer(int width_px, int height_px)
    : context_(std::make_unique<Context>()), width_(width_px), height_(height_px) {
  if (width_px < 16 || height_px < 16 || width_px > 8192 || height_px > 8192) {
    throw std::runtime_error("snapshot size must be between 16 and 8192 pixels a side");
  }
  context_->gl = osmesa_library().CreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!context_->gl) throw std::runtime_error("OSMesa: cannot create an off-screen GL context");
  context_->buffer.resize(static_cast<std::size_t>(width_px) * height_px * 4);
}

SnapshotRenderer::~SnapshotRenderer() {
  if (context_ && context_->gl) {
    osmesa_library().MakeCurrent(nullptr, nullptr, 0, 0, 0);  // releases the framebuffer bound to our buffer
    osmesa_library().DestroyContext(context_->gl);
  }
}

Eigen::Vector2d SnapshotRenderer::to_pixel(const Eigen::Vector2d& p_map) const {
  return offset_ + scale_ * (rotation_ * p_map);
}

namespace {

// The layout of the legend's rows, in pixels from the top left.
constexpr int kLegendTop = 44, kLegendRow = 15;

Eigen::Vector2d pose_point(const Pose2& p) { return Eigen::Vector2d(p.x_m, p.y_m); }

// The scale bar's length: 1 m, or 5 m when 1 m is too short to read.
double scale_bar_m(double pixels_per_metre) { return pixels_per_metre < 20.0 ? 5.0 : 1.0; }

}  // namespace

void SnapshotRenderer::vertex(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2d px = to_pixel(p_map);
  glVertex2d(px.x(), px.y());
}

void SnapshotRenderer::set_projection(const SnapshotScene& scene, const SnapshotOptions& options, const Map2D& map) {
  const WorldDescription& world = *scene.world;
  if (options.view == SnapshotView::kRobot) {
    // LPS display: robot at the centre, its x axis up, y to the left.
    const double c = std::cos(scene.truth.theta_rad), s = std::sin(scene.truth.theta_rad);
    Eigen::Matrix2d to_robot;
    to_robot << c, s, -s, c;  // map → robot axes
    Eigen::Matrix2d robot_to_screen;
    robot_to_screen << 0, -1, -1, 0;  // screen x = −y_robot, screen y (down) = −x_robot
    rotation_ = robot_to_screen * to_robot;
    scale_ = width_ / options.robot_view_span_m;
    offset_ = Eigen::Vector2d(0.5 * width_, 0.5 * height_) - scale_ * (rotation_ * Eigen::Vector2d(scene.truth.x_m, scene.truth.y_m));
  } else {
    Eigen::Vector2d lo(scene.truth.x_m, scene.truth.y_m), hi = lo;
    auto extend = [&](const Eigen::Vector2d& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const Segment2& segment : map.segments()) {
      extend(segment.from_m);
      extend(segment.to_m);
    }
    for (const FloorRegion& region : world.floor_regions) {
      extend({region.min_m[0], region.min_m[1]});
      extend({region.max_m[0], region.max_m[1]});
    }
    for (const Pose2& p : scene.truth_trail) extend({p.x_m, p.y_m});
    lo -= Eigen::Vector2d(0.6, 0.6);
    hi += Eigen::Vector2d(0.6, 0.6);
    scale_ = std::min(width_ / (hi.x() - lo.x()), (height_ - 40.0) / (hi.y() - lo.y()));
    rotation_ << 1, 0, 0, -1;  // y up on the screen
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    offset_ = Eigen::Vector2d(0.5 * width_, 0.5 * (height_ + 40.0)) - scale_ * (rotation_ * centre);
  }
}

void SnapshotRenderer::draw_floor(const WorldDescription& world) const {
  // Floor: the default surface everywhere, regions on top.
  const Rgba floor = surface_colour(world.surfaces[world.floor_surface_index].name, 0);
  glClearColor(floor.r / 255.0f, floor.g / 255.0f, floor.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  for (const FloorRegion& region : world.floor_regions) {
    colour(surface_colour(world.surfaces[region.surface_index].name, region.surface_index));
    glBegin(GL_QUADS);
    vertex({region.min_m[0], region.min_m[1]});
    vertex({region.max_m[0], region.min_m[1]});
    vertex({region.max_m[0], region.max_m[1]});
    vertex({region.min_m[0], region.max_m[1]});
    glEnd();
  }
}

void SnapshotRenderer::draw_unknown(const Map2D& map) const {
  // What an occupancy grid does not know, in map_server's unknown grey.
  glColor4ub(205, 205, 205, 255);
  for (const MapRectangle& region : map.unknown()) {
    glBegin(GL_QUADS);
    for (const Eigen::Vector2d& corner : region.corners()) vertex(corner);
    glEnd();
  }
}

void SnapshotRenderer::draw_grid() const {
  // A metre grid over what is on screen.
  const Eigen::Matrix2d back = rotation_.inverse() / scale_;
  Eigen::Vector2d lo = back * (Eigen::Vector2d(0, 0) - offset_), hi = lo;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(width_, 0), Eigen::Vector2d(0, height_), Eigen::Vector2d(width_, height_)}) {
    const Eigen::Vector2d p = back * (corner - offset_);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  glLineWidth(1.0f);
  glColor4ub(0, 0, 0, 28);
  glBegin(GL_LINES);
  for (double x = std::floor(lo.x()); x <= hi.x(); x += 1.0) {
    vertex({x, lo.y()});
    vertex({x, hi.y()});
  }
  for (double y = std::floor(lo.y()); y <= hi.y(); y += 1.0) {
    vertex({lo.x(), y});
    vertex({hi.x(), y});
  }
  glEnd();
}

void SnapshotRenderer::draw_walls(const Map2D& map) const {
  // Walls and boxes.
  colour(kWallColour);
  for (const MapRectangle& rectangle : map.rectangles()) {
    glBegin(GL_QUADS);
    for (const Eigen::Vector2d& corner : rectangle.corners()) vertex(corner);
    glEnd();
  }
}

void SnapshotRenderer::draw_artifacts(const WorldDescription& world) const {
  // Artifacts: doors as a coloured bar across their opening, corridors and
  // lanes outlined, points as small diamonds.
  glLineWidth(2.0f);
  for (const Artifact& a : world.artifacts) {
    const Eigen::Vector2d c = pose_point(a.pose);
    const Eigen::Vector2d u(std::cos(a.pose.theta_rad), std::sin(a.pose.theta_rad)), v(-u.y(), u.x());
    switch (a.kind) {
      case ArtifactKind::kDoor:
        colour(kDoorColour);
        glBegin(GL_LINES);
        vertex(c - 0.5 * a.width_m * u);
        vertex(c + 0.5 * a.width_m * u);
        glEnd();
        break;
      case ArtifactKind::kCorridor:
      case ArtifactKind::kLane:
        glColor4ub(90, 120, 160, 60);
        glBegin(GL_LINE_LOOP);
        vertex(c + 0.5 * a.length_m * u + 0.5 * a.width_m * v);
        vertex(c - 0.5 * a.length_m * u + 0.5 * a.width_m * v);
        vertex(c - 0.5 * a.length_m * u - 0.5 * a.width_m * v);
        vertex(c + 0.5 * a.length_m * u - 0.5 * a.width_m * v);
        glEnd();
        break;
      case ArtifactKind::kPoint:
      case ArtifactKind::kJunction:
      case ArtifactKind::kWall: {
        const double r = 5.0 / scale_;
        colour(kArtifactColour, 0.8);
        glBegin(GL_LINE_LOOP);
        vertex(c + r * u);
        vertex(c + r * v);
        vertex(c - r * u);
        vertex(c - r * v);
        glEnd();
        break;
      }
    }
  }
}

void SnapshotRenderer::draw_trails(const SnapshotScene& scene) const {
  // Trails: truth wide and pale beneath, so it shows where an estimate lies
  // on it; each estimate in its colour and its own line pattern.
  glLineWidth(5.0f);
  colour(kTruthTrailColour, 0.55);
  glBegin(GL_LINE_STRIP);
  for (const Pose2& p : scene.truth_trail) vertex(pose_point(p));
  glEnd();
  glLineWidth(1.5f);
  glEnable(GL_LINE_STIPPLE);
  for (std::size_t i = 0; i < scene.estimates.size(); ++i) {
    glLineStipple(2, estimate_stipple(i));
    colour(estimate_colour(i), 0.8);
    glBegin(GL_LINE_STRIP);
    for (const Pose2& p : scene.estimates[i].trail) vertex(pose_point(p));
    glEnd();
  }
  glDisable(GL_LINE_STIPPLE);
}

void SnapshotRenderer::draw_sonar(const SnapshotScene& scene) const {
  // Sonar readings: each cone's edges and the arc at the range it read;
  // direct echoes green, multi-reflections orange, false positives red,
  // max-range readings (no echo) grey.
  for (const SnapshotSonar& r : scene.sonar) {
    switch (r.kind) {
      case SonarReturnKind::kDirect: colour(kSonarDirectColour, 0.6); break;
      case SonarReturnKind::kMultiReflection: colour(kSonarMultiColour, 0.6); break;
      case SonarReturnKind::kFalsePositive:
      case SonarReturnKind::kUniform: colour(kSonarFalseColour, 0.6); break;
      case SonarReturnKind::kMaxRange: colour(kSonarMaxColour, 0.3); break;
    }
    const Eigen::Vector2d at = pose_point(r.X_map_sonar);
    auto on_arc = [&](double offset) {
      const double a = r.X_map_sonar.theta_rad + offset;
      return Eigen::Vector2d(at + r.range_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
    };
    glLineWidth(1.0f);
    glBegin(GL_LINE_STRIP);
    vertex(at);
    for (int k = 0; k <= 12; ++k) vertex(on_arc(-r.half_angle_rad + 2.0 * r.half_angle_rad * k / 12.0));
    vertex(at);
    glEnd();
  }
}

void SnapshotRenderer::draw_laser(const SnapshotScene& scene) const {
  // The latest laser scan: its endpoints, hits green, short and random readings red.
  glPointSize(3.0f);
  glBegin(GL_POINTS);
  for (const auto& [point, kind] : scene.laser_points) {
    colour(kind == LaserReturnKind::kHit ? kSonarDirectColour : kSonarFalseColour, 0.9);
    vertex(point);
  }
  glEnd();
}

void SnapshotRenderer::draw_samples(const SnapshotScene& scene) const {
  // Sample clouds, shaded by weight.
  glPointSize(2.0f);
  for (std::size_t i = 0; i < scene.estimates.size(); ++i) {
    const SnapshotEstimate& e = scene.estimates[i];
    if (e.samples.empty()) continue;
    const double heaviest = e.weights.empty() ? 1.0 : *std::max_element(e.weights.begin(), e.weights.end());
    glBegin(GL_POINTS);
    for (std::size_t k = 0; k < e.samples.size(); ++k) {
      const double w = e.weights.empty() || heaviest <= 0.0 ? 1.0 : e.weights[k] / heaviest;
      colour(estimate_colour(i), 0.15 + 0.6 * w);
      vertex(pose_point(e.samples[k]));
    }
    glEnd();
  }
}

void SnapshotRenderer::draw_robot(const SnapshotScene& scene) const {
  // The robot at ground truth: footprint and heading.
  const Eigen::Vector2d robot_at = pose_point(scene.truth);
  const double c = std::cos(scene.truth.theta_rad), s = std::sin(scene.truth.theta_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  glColor4ub(255, 255, 255, 160);
  glBegin(GL_POLYGON);
  for (const Eigen::Vector2d& corner : scene.robot_footprint_base) vertex(robot_at + R * corner);
  glEnd();
  glLineWidth(2.0f);
  colour(kTruthColour);
  glBegin(GL_LINE_LOOP);
  for (const Eigen::Vector2d& corner : scene.robot_footprint_base) vertex(robot_at + R * corner);
  glEnd();
  glBegin(GL_LINES);
  vertex(robot_at);
  vertex(robot_at + R * Eigen::Vector2d(0.3, 0.0));
  glEnd();
}

void SnapshotRenderer::draw_estimates(const SnapshotScene& scene) const {
  // Estimates: an arrow each, and the 95% ellipse of each covariance.
  for (std::size_t i = 0; i < scene.estimates.size(); ++i) {
    const SnapshotEstimate& e = scene.estimates[i];
    const Eigen::Vector2d at = pose_point(e.pose);
    const Eigen::Vector2d u(std::cos(e.pose.theta_rad), std::sin(e.pose.theta_rad)), v(-u.y(), u.x());
    colour(estimate_colour(i));
    glLineWidth(2.0f);
    glBegin(GL_LINES);
    vertex(at);
    vertex(at + 0.25 * u);
    vertex(at + 0.25 * u);
    vertex(at + 0.17 * u + 0.05 * v);
    vertex(at + 0.25 * u);
    vertex(at + 0.17 * u - 0.05 * v);
    glEnd();
    if (e.covariance) {
      const ErrorEllipse ellipse = error_ellipse(e.covariance->topLeftCorner<2, 2>(), 0.95);
      const Eigen::Vector2d major(std::cos(ellipse.orientation_rad), std::sin(ellipse.orientation_rad));
      const Eigen::Vector2d minor(-major.y(), major.x());
      glLineWidth(1.5f);
      glBegin(GL_LINE_LOOP);
      for (int k = 0; k < 96; ++k) {
        const double phi = 2.0 * M_PI * k / 96.0;
        vertex(at + ellipse.semi_major_m * std::cos(phi) * major + ellipse.semi_minor_m * std::sin(phi) * minor);
      }
      glEnd();
    }
  }
}

void SnapshotRenderer::draw_legend(const std::vector<SnapshotLegendRow>& legend) const {
  {
    // A pale panel behind the legend keeps it readable over the map.
    const int bottom = kLegendTop + kLegendRow * static_cast<int>(legend.size() - 1) + 6;
    glColor4ub(255, 255, 255, 170);
    glBegin(GL_QUADS);
    glVertex2d(10, kLegendTop - 12);
    glVertex2d(290, kLegendTop - 12);
    glVertex2d(290, bottom);
    glVertex2d(10, bottom);
    glEnd();
  }
  for (std::size_t row = 0; row < legend.size(); ++row) {
    const SnapshotLegendRow& l = legend[row];
    const double y = kLegendTop + kLegendRow * static_cast<double>(row) - 4.0;
    colour(l.colour, l.mark == SnapshotLegendRow::Mark::kWideLine ? 0.55 : 1.0);
    switch (l.mark) {
      case SnapshotLegendRow::Mark::kLine:
      case SnapshotLegendRow::Mark::kWideLine:
        glLineWidth(l.mark == SnapshotLegendRow::Mark::kWideLine ? 5.0f : 2.0f);
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(2, l.stipple);
        glBegin(GL_LINES);
        glVertex2d(16, y);
        glVertex2d(40, y);
        glEnd();
        glDisable(GL_LINE_STIPPLE);
        break;
      case SnapshotLegendRow::Mark::kSwatch:
        for (const GLenum mode : {GL_QUADS, GL_LINE_LOOP}) {  // the surface's colour, outlined
          if (mode == GL_LINE_LOOP) colour(kWallColour, 0.5);
          glLineWidth(1.0f);
          glBegin(mode);
          glVertex2d(18, y - 5);
          glVertex2d(38, y - 5);
          glVertex2d(38, y + 5);
          glVertex2d(18, y + 5);
          glEnd();
        }
        break;
      case SnapshotLegendRow::Mark::kDots:
        glPointSize(2.0f);
        glBegin(GL_POINTS);
        for (int k = 0; k < 8; ++k) glVertex2d(18 + 3 * k, y + ((k % 3) - 1) * 3);
        glEnd();
        break;
      case SnapshotLegendRow::Mark::kCone:
        glLineWidth(1.5f);
        glBegin(GL_LINE_STRIP);
        glVertex2d(18, y);
        glVertex2d(38, y - 5);
        glVertex2d(38, y + 5);
        glVertex2d(18, y);
        glEnd();
        break;
      case SnapshotLegendRow::Mark::kDiamond:
        glLineWidth(2.0f);
        glBegin(GL_LINE_LOOP);
        glVertex2d(28, y - 5);
        glVertex2d(33, y);
        glVertex2d(28, y + 5);
        glVertex2d(23, y);
        glEnd();
        break;
    }
  }
}

void SnapshotRenderer::draw_scale_bar() const {
  const double bar_m = scale_bar_m(scale_);
  // Scale bar: 1 m (or 5 m when 1 m is too short to read), bottom left.
  glLineWidth(3.0f);
  glColor4ub(20, 20, 20, 255);
  glBegin(GL_LINES);
  glVertex2d(16, height_ - 16);
  glVertex2d(16 + bar_m * scale_, height_ - 16);
  glEnd();
}

RgbaImage SnapshotRenderer::read_back_and_label(const SnapshotScene& scene, const SnapshotOptions& options,
                                                  const std::vector<SnapshotLegendRow>& legend) {
  // Read back (OSMesa's rows run bottom-up) and draw the text.
  const WorldDescription& world = *scene.world;
  const double bar_m = scale_bar_m(scale_);
  RgbaImage image(width_, height_);
  for (int y = 0; y < height_; ++y) {
    std::copy_n(&context_->buffer[static_cast<std::size_t>(height_ - 1 - y) * width_ * 4], width_ * 4,
                &image.pixels[static_cast<std::size_t>(y) * width_ * 4]);
  }
  for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;
  TextRasterizer& text = context_->text;
  TextRasterizer& small = context_->small_text;
  text.draw(image, 12, 22, scene.title + "   t = " + format("%.1f s", scene.t_s) +
                              (options.view == SnapshotView::kRobot ? "   (robot view: x up, y left)" : ""),
            kTruthColour);
  small.draw(image, 16, height_ - 22, format("%.0f m", bar_m), kTruthColour);
  for (std::size_t row = 0; row < legend.size(); ++row) {
    const Rgba words = legend[row].mark == SnapshotLegendRow::Mark::kLine || legend[row].mark == SnapshotLegendRow::Mark::kDots
                           ? legend[row].colour
                           : kTruthColour;
    small.draw(image, 46, kLegendTop + kLegendRow * static_cast<int>(row), legend[row].words, words);
  }
  for (const Artifact& a : world.artifacts) {
    if (a.kind == ArtifactKind::kLane || a.kind == ArtifactKind::kWall) continue;
    const Eigen::Vector2d p = to_pixel(pose_point(a.pose));
    small.draw(image, static_cast<int>(p.x()) + 6, static_cast<int>(p.y()) - 4, a.name, {60, 80, 110, 255});
  }
  return image;
}

// The layers bottom up: floor, what a grid does not know, the metre grid,
// walls, artifacts, trails, sonar cones, the laser scan, sample clouds, the
// robot, the estimates, the legend and the scale bar; then the text.
RgbaImage SnapshotRenderer::render(const SnapshotScene& scene, const SnapshotOptions& options) {
  if (!osmesa_library().MakeCurrent(context_->gl, context_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
  const WorldDescription& world = *scene.world;
  const Map2D map = build_map(world);
  set_projection(scene, options, map);
  glViewport(0, 0, width_, height_);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, width_, height_, 0, -1, 1);  // pixel coordinates, y down
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_LINE_SMOOTH);
  glEnable(GL_POINT_SMOOTH);

  draw_floor(world);
  draw_unknown(map);
  draw_grid();
  draw_walls(map);
  draw_artifacts(world);
  draw_trails(scene);
  draw_sonar(scene);
  draw_laser(scene);
  draw_samples(scene);
  draw_robot(scene);
  draw_estimates(scene);
  const std::vector<SnapshotLegendRow> legend = snapshot_legend(scene);
  draw_legend(legend);
  draw_scale_bar();
  glFinish();
  return read_back_and_label(scene, options, legend);
}

}  // namespace driftlab
