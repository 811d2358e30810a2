// SPDX-License-Identifier: Apache-2.0
// A run as the messages of its bag (`driftlab run --bag`), for the tools
// people look at runs with (rviz, Foxglove, PlotJuggler), for replay and for
// playing into an estimator; the same topics in every format (run_bag.h):
//   /clock                 rosgraph_msgs/Clock at every record
//   /tf                    map -> base_link: the truth, at every encoder sample;
//                          map -> NAME/odom -> NAME/base_link for each estimate NAME,
//                          at every record (odom -> base_link is the raw wheel
//                          odometry, map -> odom the estimator's correction of it)
//   /tf_static             base_link -> each sonar link (and the laser's)
//   /truth                 geometry_msgs/PoseStamped, the truth at every encoder sample
//   /estimate/NAME         nav_msgs/Odometry with the estimate's covariance (x, y, yaw)
//   /joint_states          sensor_msgs/JointState: the wheel joints' encoder angles
//                          (ticks times 2π over ticks a revolution: rounding gives the ticks back)
//   /sonar                 sensor_msgs/Range for every reading, frame_id its sonar link;
//                          a max-range reading is +Inf (REP 117)
//   /driftlab/sonar_kind   std_msgs/UInt8, each reading's kind (the simulator's truth
//                          about the echo), one a reading in the same order
//   /scan                  sensor_msgs/LaserScan, when the laser runs (+Inf where nothing returned)
//   /driftlab/laser_kind   std_msgs/UInt8MultiArray, each scan's beams' kinds, one a scan in the same order
//   /map                   nav_msgs/OccupancyGrid of the map, 5 cm cells (coarser past 4 million)
//   /map_outline           visualization_msgs/MarkerArray: the map's outlines as a line list (ROS 1 bags)
//   /driftlab/scenario     std_msgs/String: the config the run was made from
// Header stamps are the run's own (whole nanoseconds), poses exact doubles
// and each heading a quaternion that reads back to it bit for bit, so the
// bag replays to the run's hash. The bag's receive times are the stamps (at
// least 1 ns, the earliest a bag holds).
#pragma once

#include <Eigen/Geometry>

#include "sim/logs/run_bag_sink.h"
#include "sim/session/estimation_setup.h"
#include "sim/session/run_result.h"

namespace driftlab {

// `result` must hold every record and encoder reading (RunOptions::keep_encoder_readings, no keep_last).
void write_run_messages(const EstimationSetup& setup, const RunResult& result, RunBagSink* sink);

// The unit quaternion of a heading that yaw_of (sim/logs/bag_log.h) reads
// back to the same double: among those within a few ulps of (0, 0, sin θ/2, cos θ/2).
Eigen::Quaterniond quaternion_of_yaw(double yaw_rad);

}  // namespace driftlab
