// SPDX-License-Identifier: Apache-2.0
#include "sim/model/robot_description.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "sim/config/config_error.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

DiffDriveGeometry RobotDescription::nominal_geometry() const {
  DiffDriveGeometry geometry;
  geometry.wheel_radius_m = 0.5 * (left_wheel.radius_m + right_wheel.radius_m);
  geometry.wheel_separation_m = std::abs(left_wheel.p_base_wheel_m.y() - right_wheel.p_base_wheel_m.y());
  geometry.ticks_per_wheel_rev = drive.ticks_per_wheel_rev();
  return geometry;
}

std::vector<Eigen::Vector2d> RobotDescription::footprint_base() const {
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  bool any = false;
  for (const CollisionShape& shape : chassis_shapes) {
    if (shape.kind != CollisionShape::Kind::kBox) continue;
    const Eigen::Vector3d c = shape.X_base_shape.translation(), h = 0.5 * shape.box_size_m;
    min_x = any ? std::min(min_x, c.x() - h.x()) : c.x() - h.x();
    max_x = any ? std::max(max_x, c.x() + h.x()) : c.x() + h.x();
    min_y = any ? std::min(min_y, c.y() - h.y()) : c.y() - h.y();
    max_y = any ? std::max(max_y, c.y() + h.y()) : c.y() + h.y();
    any = true;
  }
  // The wheels stand out either side of the box.
  const double half_track = 0.5 * (left_wheel.p_base_wheel_m.y() - right_wheel.p_base_wheel_m.y()) +
                            0.5 * left_wheel.width_m;
  min_y = std::min(min_y, -half_track);
  max_y = std::max(max_y, half_track);
  return {{max_x, max_y}, {min_x, max_y}, {min_x, min_y}, {max_x, min_y}};
}

namespace {

// Captures urdfdom's console_bridge messages instead of letting them reach stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level == console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
    if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN && first_warning_.empty()) first_warning_ = text;
  }
  // The first error, or failing that the first warning.
  const std::string& first_error() const { return first_error_.empty() ? first_warning_ : first_error_; }

 private:
  std::string first_error_;
  std::string first_warning_;
};

// TinyXML and urdfdom recurse once per level of nesting: a robot file of a
// few hundred kB of nested elements would overflow the stack inside them. A
// URDF nests a handful of levels; the text is scanned for its depth first.
constexpr int kMostXmlDepth = 100;

// Whether an element of `text` nests deeper than kMostXmlDepth, with the
// position (*line, *column) of the first that does.
bool xml_nests_too_deep(const std::string& text, int* line, int* column) {
  int depth = 0;
  int ln = 1, col = 1;
  std::size_t i = 0;
  const auto advance_to = [&](std::size_t end) {  // moves i to `end`, counting lines
    for (; i < end && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++ln;
        col = 1;
      } else {
        ++col;
      }
    }
  };
  const auto skip_past = [&](const char* terminator) {
    const std::size_t end = text.find(terminator, i);
    advance_to(end == std::string::npos ? text.size() : end + std::strlen(terminator));
  };
  while (i < text.size()) {
    if (text[i] != '<') {
      advance_to(i + 1);
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (text.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (text.compare(i, 2, "<!") == 0 || text.compare(i, 2, "</") == 0) {
      if (text[i + 1] == '/') --depth;
      skip_past(">");
    } else {
      const int tag_line = ln, tag_column = col;
      // To the tag's end, outside quoted attribute values.
      std::size_t end = i + 1;
      char quote = 0;
      for (; end < text.size(); ++end) {
        if (quote) {
          if (text[end] == quote) quote = 0;
        } else if (text[end] == '"' || text[end] == '\'') {
          quote = text[end];
        } else if (text[end] == '>') {
          break;
        }
      }
      const bool self_closing = end < text.size() && end > i + 1 && text[end - 1] == '/';
      if (!self_closing && ++depth > kMostXmlDepth) {
        *line = tag_line;
        *column = tag_column;
        return true;
      }
      advance_to(end + 1);
    }
  }
  return false;
}

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string* error) {
  static std::mutex console_bridge_mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(console_bridge_mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  *error = handler.first_error();
  return model;
}

// A robot's size, masses and drive have upper bounds, so that no product of
// them overflows a tick count or a physics step (a wheel of radius 1e300 made
// NaN of the truth): generous for any mobile robot, Pioneer-class or not.
constexpr double kMostRobotExtent_m = 100.0;         // a shape's size, an origin's offset
constexpr double kLeastWheelRadius_m = 1e-3;
constexpr double kMostMass_kg = 1e6;
constexpr double kMostInertia_kgm2 = 1e8;
constexpr double kMostTicksPerWheelRev = 1e9;        // with the speed bound: ticks stay far inside int64

// Finite, and no farther from its parent than a robot is large.
bool is_finite(const urdf::Pose& pose) {
  for (const double v : {pose.position.x, pose.position.y, pose.position.z, pose.rotation.x, pose.rotation.y,
                         pose.rotation.z, pose.rotation.w}) {
    if (!std::isfinite(v)) return false;
  }
  return std::abs(pose.position.x) <= kMostRobotExtent_m && std::abs(pose.position.y) <= kMostRobotExtent_m &&
         std::abs(pose.position.z) <= kMostRobotExtent_m;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Builds positioned errors for the URDF's elements by name.
class UrdfPositions {
 public:
  UrdfPositions(const std::string& file, const TiXmlElement* robot) : file_(file) {
    robot_ = {file, robot->Row(), robot->Column()};
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const char* name = e->Attribute("name");
      if (name) elements_[std::string(e->Value()) + ":" + name] = {file, e->Row(), e->Column()};
    }
  }
  SourcePosition of(const std::string& kind, const std::string& name) const {
    const auto it = elements_.find(kind + ":" + name);
    return it == elements_.end() ? robot_ : it->second;
  }
  SourcePosition robot() const { return robot_; }
  SourcePosition element(const TiXmlElement* e) const { return {file_, e->Row(), e->Column()}; }

 private:
  std::string file_;
  SourcePosition robot_;
  std::map<std::string, SourcePosition> elements_;
};

double positive_attribute(const UrdfPositions& where, const TiXmlElement* element,
                          const std::string& attribute, double most = INFINITY, const char* most_text = "") {
  const std::string field = std::string(element->Value()) + "." + attribute;
  const char* text = element->Attribute(attribute.c_str());
  if (!text) throw ConfigError(where.element(element), field + " is required");
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value) || !(value > 0.0 && value <= most)) {
    throw ConfigError(where.element(element), field + " must be a finite number > 0" +
                                                  (std::isinf(most) ? std::string() : " and <= " + std::string(most_text)) +
                                                  ", got '" + std::string(text) + "'");
  }
  return value;
}

std::string required_attribute(const UrdfPositions& where, const TiXmlElement* element,
                               const std::string& attribute) {
  const char* text = element->Attribute(attribute.c_str());
  if (!text || !*text) {
    throw ConfigError(where.element(element),
                      std::string(element->Value()) + "." + attribute + " is required");
  }
  return text;
}

Eigen::Matrix3d inertia_matrix(const urdf::Inertial& inertial) {
  Eigen::Matrix3d I;
  I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz,
      inertial.ixz, inertial.iyz, inertial.izz;
  return I;
}

struct LinkInBase {
  urdf::LinkConstSharedPtr link;
  Eigen::Isometry3d X_base_link;
};

class RobotLoader {
 public:
  RobotLoader(const std::string& path, const urdf::ModelInterface& model, const UrdfPositions& where)
      : path_(path), model_(model), where_(where) {}

  RobotDescription load(const TiXmlElement* extension) {
    RobotDescription robot;
    robot.name = model_.getName();
    robot.source_file = path_;
    read_drive(extension, &robot.drive);
    collect_chassis(model_.getRoot(), Eigen::Isometry3d::Identity());
    for (const LinkInBase& part : chassis_links_) add_chassis_link(part, &robot);
    if (!(robot.chassis_mass.mass_kg > 0.0)) {
      throw ConfigError(where_.of("link", model_.getRoot()->name),
                        "link '" + model_.getRoot()->name + "': the chassis needs an <inertial> with mass > 0");
    }
    robot.left_wheel = read_wheel(left_joint_);
    robot.right_wheel = read_wheel(right_joint_);
    const double separation = robot.left_wheel.p_base_wheel_m.y() - robot.right_wheel.p_base_wheel_m.y();
    if (!(separation > 1e-3)) {
      throw ConfigError(where_.of("joint", left_joint_),
                        "joint '" + left_joint_ + "': the left wheel must lie left (+y) of the right wheel, "
                        "with an axle longer than 1 mm; got a separation of " + std::to_string(separation) + " m");
    }
    read_sonars(extension, &robot);
    read_laser(extension, &robot);
    return robot;
  }

 private:
  void read_drive(const TiXmlElement* extension, DriveParameters* drive) {
    const TiXmlElement* element = extension->FirstChildElement("drive");
    if (!element) throw ConfigError(where_.element(extension), "driftlab.drive is required");
    left_joint_ = required_attribute(where_, element, "left_wheel_joint");
    right_joint_ = required_attribute(where_, element, "right_wheel_joint");
    drive->encoder_ticks_per_motor_rev = positive_attribute(where_, element, "encoder_ticks_per_motor_rev", 1e7, "1e7");
    drive->gear_ratio = positive_attribute(where_, element, "gear_ratio", 1e4, "1e4");
    drive->max_wheel_torque_nm = positive_attribute(where_, element, "max_wheel_torque_nm", 1e5, "1e5");
    drive->max_wheel_speed_rad_s = positive_attribute(where_, element, "max_wheel_speed_rad_s", 1e3, "1000");
    if (!(drive->ticks_per_wheel_rev() <= kMostTicksPerWheelRev)) {
      throw ConfigError(where_.element(element), "driftlab.drive: encoder_ticks_per_motor_rev times gear_ratio (" +
                                                     std::to_string(drive->ticks_per_wheel_rev()) +
                                                     " ticks a wheel turn) must be at most 1e9");
    }
    for (const std::string& joint : {left_joint_, right_joint_}) {
      const auto found = model_.getJoint(joint);
      if (!found) {
        throw ConfigError(where_.element(element), "driftlab.drive names joint '" + joint +
                                                       "', which the robot does not have");
      }
      if (found->type != urdf::Joint::CONTINUOUS) {
        throw ConfigError(where_.of("joint", joint),
                          "joint '" + joint + "': a drive wheel's joint must be of type continuous");
      }
    }
    if (left_joint_ == right_joint_) {
      throw ConfigError(where_.element(element), "driftlab.drive: the two wheels need two different joints");
    }
  }

  // base_link and every link reached from it through fixed joints form the chassis.
  void collect_chassis(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& X_base_link) {
    chassis_links_.push_back({link, X_base_link});
    link_poses_[link->name] = X_base_link;
    for (const auto& joint : link->child_joints) {
      if (!is_finite(joint->parent_to_joint_origin_transform)) {
        throw ConfigError(where_.of("joint", joint->name), "joint '" + joint->name + "': origin must be finite and within 100 m");
      }
      const Eigen::Isometry3d X_base_child = X_base_link * to_isometry(joint->parent_to_joint_origin_transform);
      if (joint->type == urdf::Joint::FIXED) {
        collect_chassis(model_.getLink(joint->child_link_name), X_base_child);
      } else if (joint->name == left_joint_ || joint->name == right_joint_) {  // continuous, checked
        wheel_joint_poses_[joint->name] = X_base_child;
        if (!model_.getLink(joint->child_link_name)->child_joints.empty()) {
          throw ConfigError(where_.of("link", joint->child_link_name),
                            "link '" + joint->child_link_name + "': a wheel link cannot carry other links");
        }
      } else {
        throw ConfigError(where_.of("joint", joint->name),
                          "joint '" + joint->name +
                              "': only fixed joints and the two drive wheels' continuous joints are supported");
      }
    }
  }

  CollisionShape read_shape(const urdf::Collision& collision, const Eigen::Isometry3d& X_base_link,
                            const std::string& link_name) const {
    CollisionShape shape;
    if (!is_finite(collision.origin)) {
      throw ConfigError(where_.of("link", link_name), "link '" + link_name + "': collision origin must be finite and within 100 m");
    }
    shape.X_base_shape = X_base_link * to_isometry(collision.origin);
    const urdf::Geometry* geometry = collision.geometry.get();
    if (!geometry) {
      throw ConfigError(where_.of("link", link_name), "link '" + link_name + "': collision without geometry");
    }
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& dim = static_cast<const urdf::Box*>(geometry)->dim;
        shape.kind = CollisionShape::Kind::kBox;
        shape.box_size_m = Eigen::Vector3d(dim.x, dim.y, dim.z);
        if (!(shape.box_size_m.minCoeff() > 0.0 && shape.box_size_m.maxCoeff() <= kMostRobotExtent_m)) {
          throw ConfigError(where_.of("link", link_name), "link '" + link_name + "': box size must be > 0 and <= 100 m");
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto* cylinder = static_cast<const urdf::Cylinder*>(geometry);
        shape.kind = CollisionShape::Kind::kCylinder;
        shape.radius_m = cylinder->radius;
        shape.length_m = cylinder->length;
        if (!(shape.radius_m > 0.0 && shape.length_m > 0.0 && shape.radius_m <= kMostRobotExtent_m &&
              shape.length_m <= kMostRobotExtent_m)) {
          throw ConfigError(where_.of("link", link_name),
                            "link '" + link_name + "': cylinder radius and length must be > 0 and <= 100 m");
        }
        break;
      }
      case urdf::Geometry::SPHERE:
        shape.kind = CollisionShape::Kind::kSphere;
        shape.radius_m = static_cast<const urdf::Sphere*>(geometry)->radius;
        if (!(shape.radius_m > 0.0 && shape.radius_m <= kMostRobotExtent_m)) {
          throw ConfigError(where_.of("link", link_name), "link '" + link_name + "': sphere radius must be > 0 and <= 100 m");
        }
        break;
      default:
        throw ConfigError(where_.of("link", link_name),
                          "link '" + link_name + "': only box, cylinder and sphere collisions are supported");
    }
    return shape;
  }

  void add_chassis_link(const LinkInBase& part, RobotDescription* robot) const {
    for (const auto& collision : part.link->collision_array) {
      robot->chassis_shapes.push_back(read_shape(*collision, part.X_base_link, part.link->name));
    }
    if (!part.link->inertial) return;
    const urdf::Inertial& inertial = *part.link->inertial;
    if (!(inertial.mass >= 0.0 && inertial.mass <= kMostMass_kg) || !is_finite(inertial.origin) ||
        !(inertia_matrix(inertial).cwiseAbs().maxCoeff() <= kMostInertia_kgm2)) {
      throw ConfigError(where_.of("link", part.link->name),
                        "link '" + part.link->name + "': inertial mass must lie in [0, 1e6] kg, its origin within 100 m "
                        "and its inertia within 1e8 kg m2");
    }
    // Combine about the joint centre of mass (parallel-axis theorem).
    const Eigen::Isometry3d X_base_inertial = part.X_base_link * to_isometry(inertial.origin);
    const Eigen::Matrix3d R = X_base_inertial.linear();
    const Eigen::Matrix3d I_part = R * inertia_matrix(inertial) * R.transpose();
    MassProperties& total = robot->chassis_mass;
    const double mass = total.mass_kg + inertial.mass;
    if (!(mass > 0.0)) return;
    const Eigen::Vector3d com = (total.mass_kg * total.p_base_com_m + inertial.mass * X_base_inertial.translation()) / mass;
    auto shifted = [](const Eigen::Matrix3d& I, double m, const Eigen::Vector3d& d) -> Eigen::Matrix3d {
      return I + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    };
    total.inertia_com_kgm2 = shifted(total.inertia_com_kgm2, total.mass_kg, total.p_base_com_m - com) +
                             shifted(I_part, inertial.mass, X_base_inertial.translation() - com);
    total.mass_kg = mass;
    total.p_base_com_m = com;
  }

  WheelDescription read_wheel(const std::string& joint_name) const {
    const auto joint = model_.getJoint(joint_name);
    const auto pose = wheel_joint_poses_.find(joint_name);
    if (pose == wheel_joint_poses_.end()) {
      throw ConfigError(where_.of("joint", joint_name),
                        "joint '" + joint_name + "': a drive wheel must hang from the chassis (base_link or a link fixed to it)");
    }
    const auto link = model_.getLink(joint->child_link_name);
    WheelDescription wheel;
    wheel.joint_name = joint_name;
    wheel.link_name = link->name;
    const Eigen::Isometry3d& X_base_joint = pose->second;
    Eigen::Vector3d axis = X_base_joint.linear() * Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 0.0) || std::abs(axis.normalized().y()) < 0.999) {
      throw ConfigError(where_.of("joint", joint_name),
                        "joint '" + joint_name + "': the wheel axis must lie along base_link's y axis");
    }
    wheel.axis_base = Eigen::Vector3d::UnitY();  // positive rotation about +y rolls the robot forward
    if (link->collision_array.size() != 1 || !link->collision_array[0]->geometry ||
        link->collision_array[0]->geometry->type != urdf::Geometry::CYLINDER) {
      throw ConfigError(where_.of("link", link->name),
                        "link '" + link->name + "': a drive wheel needs exactly one cylinder collision");
    }
    const CollisionShape tyre = read_shape(*link->collision_array[0], X_base_joint, link->name);
    const Eigen::Vector3d cylinder_axis = tyre.X_base_shape.linear().col(2);
    if (std::abs(cylinder_axis.y()) < 0.999) {
      throw ConfigError(where_.of("link", link->name),
                        "link '" + link->name + "': the tyre cylinder's axis must lie along the wheel axis");
    }
    wheel.p_base_wheel_m = tyre.X_base_shape.translation();
    wheel.radius_m = tyre.radius_m;
    if (!(wheel.radius_m >= kLeastWheelRadius_m)) {
      throw ConfigError(where_.of("link", link->name), "link '" + link->name + "': a drive wheel's radius must be at least 1 mm");
    }
    wheel.width_m = tyre.length_m;
    if (!link->inertial || !(link->inertial->mass > 0.0 && link->inertial->mass <= kMostMass_kg) ||
        !is_finite(link->inertial->origin) || !(inertia_matrix(*link->inertial).cwiseAbs().maxCoeff() <= kMostInertia_kgm2)) {
      throw ConfigError(where_.of("link", link->name), "link '" + link->name +
                                                           "': a wheel needs an <inertial> with mass in (0, 1e6] kg, its origin "
                                                           "within 100 m and its inertia within 1e8 kg m2");
    }
    wheel.mass_kg = link->inertial->mass;
    const Eigen::Matrix3d R = X_base_joint.linear() * to_isometry(link->inertial->origin).linear();
    const Eigen::Matrix3d I = R * inertia_matrix(*link->inertial) * R.transpose();
    wheel.axial_inertia_kgm2 = I(1, 1);
    wheel.radial_inertia_kgm2 = 0.5 * (I(0, 0) + I(2, 2));
    if (!(wheel.axial_inertia_kgm2 > 0.0 && wheel.radial_inertia_kgm2 > 0.0) || !I.allFinite()) {
      throw ConfigError(where_.of("link", link->name), "link '" + link->name + "': wheel inertia must be > 0");
    }
    return wheel;
  }

  void read_sonars(const TiXmlElement* extension, RobotDescription* robot) const {
    for (const TiXmlElement* e = extension->FirstChildElement("sonar"); e; e = e->NextSiblingElement("sonar")) {
      const std::string link = required_attribute(where_, e, "link");
      const auto pose = link_poses_.find(link);
      if (pose == link_poses_.end()) {
        throw ConfigError(where_.element(e), "driftlab.sonar.link '" + link +
                                                 "' must name a link fixed to the chassis");
      }
      // A transducer belongs on the chassis: within 5 cm of its outline.
      const std::vector<Eigen::Vector2d> outline = robot->footprint_base();
      const Eigen::Vector3d p = pose->second.translation();
      constexpr double kMargin_m = 0.05;
      if (p.x() > outline[0].x() + kMargin_m || p.x() < outline[1].x() - kMargin_m || p.y() > outline[0].y() + kMargin_m ||
          p.y() < outline[2].y() - kMargin_m) {
        char text[256];
        std::snprintf(text, sizeof text, "' sits at (%.3f, %.3f) m in base_link, outside the chassis (x %.3f to %.3f m, y %.3f to %.3f m, and 5 cm to spare)",
                      p.x(), p.y(), outline[1].x(), outline[0].x(), outline[2].y(), outline[0].y());
        throw ConfigError(where_.element(e), "driftlab.sonar.link '" + link + text);
      }
      robot->sonars.push_back({link, pose->second});
    }
  }

  void read_laser(const TiXmlElement* extension, RobotDescription* robot) const {
    const TiXmlElement* e = extension->FirstChildElement("laser");
    if (!e) return;
    if (e->NextSiblingElement("laser")) {
      throw ConfigError(where_.element(e->NextSiblingElement("laser")), "driftlab.laser: a robot has at most one laser");
    }
    LaserMount laser;
    laser.link_name = required_attribute(where_, e, "link");
    const auto pose = link_poses_.find(laser.link_name);
    if (pose == link_poses_.end()) {
      throw ConfigError(where_.element(e), "driftlab.laser.link '" + laser.link_name + "' must name a link fixed to the chassis");
    }
    laser.X_base_laser = pose->second;
    // A planar scanner's plane is level: its z axis is base_link's.
    if (!(laser.X_base_laser.linear().col(2).z() > 1.0 - 1e-9)) {
      throw ConfigError(where_.element(e), "driftlab.laser.link '" + laser.link_name +
                                               "' must be level (turned about z only): the scan is planar");
    }
    const double beams = positive_attribute(where_, e, "beams");
    if (beams != std::floor(beams) || beams > LaserMount::kMostBeams) {
      throw ConfigError(where_.element(e), "laser.beams must be a whole number from 1 to " +
                                               std::to_string(LaserMount::kMostBeams) + ", got '" + e->Attribute("beams") + "'");
    }
    laser.beams = static_cast<int>(beams);
    const auto bounded = [&](const char* attribute, double most, const char* unit) {
      const double value = positive_attribute(where_, e, attribute);
      if (value > most) {
        char text[96];
        std::snprintf(text, sizeof text, " must be at most %g %s, got '", most, unit);
        throw ConfigError(where_.element(e), std::string("laser.") + attribute + text + e->Attribute(attribute) + "'");
      }
      return value;
    };
    laser.fov_rad = bounded("fov_rad", 2.0 * M_PI, "rad");
    laser.rate_hz = bounded("rate_hz", 100.0, "Hz");
    laser.range_max_m = bounded("range_max_m", 100.0, "m");
    if (e->Attribute("range_min_m")) {
      char* end = nullptr;
      const char* text = e->Attribute("range_min_m");
      laser.range_min_m = std::strtod(text, &end);
      if (end == text || *end != '\0' || !(laser.range_min_m >= 0.0 && laser.range_min_m < laser.range_max_m)) {
        throw ConfigError(where_.element(e), "laser.range_min_m must be >= 0 and below range_max_m, got '" +
                                                 std::string(text) + "'");
      }
    }
    robot->laser = laser;
  }

  std::string path_;
  const urdf::ModelInterface& model_;
  const UrdfPositions& where_;
  std::string left_joint_, right_joint_;
  std::vector<LinkInBase> chassis_links_;
  std::map<std::string, Eigen::Isometry3d> link_poses_;
  std::map<std::string, Eigen::Isometry3d> wheel_joint_poses_;
};

// A URDF's joints must make a tree of links. urdfdom links each child to its
// parent with shared pointers, so a joint loop (a link its own child, or a
// ring of joints) is never freed, whether it then accepts the model or not;
// such a file is refused here, before urdfdom sees it.
void check_joints_form_a_tree(const UrdfPositions& where, const TiXmlElement* robot) {
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
    const char* name_attribute = joint->Attribute("name");
    const std::string name = name_attribute ? name_attribute : "";
    const TiXmlElement* parent = joint->FirstChildElement("parent");
    const TiXmlElement* child = joint->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (!parent_link || !child_link) continue;  // urdfdom names what is missing
    if (std::string(parent_link) == child_link) {
      throw ConfigError(where.element(joint), "joint '" + name + "': link '" + child_link + "' cannot be its own parent");
    }
    if (!parent_of.emplace(child_link, parent_link).second) {
      throw ConfigError(where.element(joint), "joint '" + name + "': link '" + child_link +
                                                  "' is already the child of another joint; a link has one parent");
    }
  }
  for (const auto& [link, parent] : parent_of) {
    std::string at = parent;
    for (std::size_t steps = 0; parent_of.count(at); ++steps) {
      at = parent_of.at(at);
      if (at == link || steps > parent_of.size()) {
        throw ConfigError(where.of("link", link), "link '" + link + "': the joints form a loop through it; they must make a tree");
      }
    }
  }
}
}  // namespace

RobotDescription load_robot(const std::string& path) {
  const std::string text = read_config_text(path);
  int deep_line = 0, deep_column = 0;
  if (xml_nests_too_deep(text, &deep_line, &deep_column)) {
    throw ConfigError({path, deep_line, deep_column},
                      "elements nest deeper than " + std::to_string(kMostXmlDepth) + " levels; a URDF needs a handful");
  }

  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error()) {
    throw ConfigError({path, document.ErrorRow(), document.ErrorCol()},
                      std::string("XML syntax error: ") + document.ErrorDesc());
  }
  const TiXmlElement* robot_element = document.RootElement();
  if (!robot_element || std::string(robot_element->Value()) != "robot") {
    throw ConfigError({path, 1, 1}, "expected a <robot> element at the top level");
  }
  const UrdfPositions where(path, robot_element);
  const TiXmlElement* extension = robot_element->FirstChildElement("driftlab");
  if (!extension) {
    throw ConfigError(where.robot(), "robot: the <driftlab> extension element (drive parameters) is required");
  }

  check_joints_form_a_tree(where, robot_element);
  std::string urdf_error;
  const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(text, &urdf_error);
  if (!model) {
    throw ConfigError(where.robot(), "urdfdom rejected the model: " +
                                         (urdf_error.empty() ? std::string("no reason given") : urdf_error));
  }
  return RobotLoader(path, *model, where).load(extension);
}

}  // namespace driftlab
