# SPDX-License-Identifier: Apache-2.0
add_library(driftlab_logs STATIC
  log_text.cpp
  odometry_log.cpp
  truth_log.cpp
  trajectory_file.cpp
  trajectory_score.cpp
  time_offset.cpp
  sonar_log.cpp
  laser_log.cpp
  bag_reader.cpp
  ros1_bag_file.cpp
  ros1_bag_reader.cpp
  ros2_bag_reader.cpp
  bag_message_decode.cpp
  lz4_frame.cpp
  serialized_messages.cpp
  read_progress.cpp
  rosbag2_compression.cpp
  mcap_format.cpp
  mcap_writer.cpp
  mcap_bag_reader.cpp
  ros1_bag_writer.cpp
  ros2_bag_writer.cpp
  ros2_message_encode.cpp
  run_bag_messages.cpp
  run_bag.cpp
  ros_console.cpp
  bag_log.cpp
  log_replay.cpp
  odometry_fit.cpp
  fit_validation.cpp
  calibration_pairs.cpp
  square_stops.cpp
)
target_link_libraries(driftlab_logs PUBLIC driftlab_session)

# ROS 1 bags: read by driftlab (ros1_bag_file.h, its chunks bz2 or LZ4 frames),
# written by Debian's rosbag_storage; the message headers for both, without a ROS
# installation. Its headers reach ROS 2's pluginlib (for bag encryption
# plugins), whose own headers sit one folder down in each package.
pkg_check_modules(ROSBAG REQUIRED IMPORTED_TARGET roscpp_serialization rostime cpp_common)
find_library(ROSBAG_STORAGE_LIBRARY rosbag_storage REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_package(BZip2 REQUIRED)
find_path(PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATHS /usr/include/pluginlib REQUIRED)
find_path(ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
find_path(NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h REQUIRED)
find_path(TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h REQUIRED)
set(ros_header_dirs ${PLUGINLIB_INCLUDE_DIR})
foreach(package class_loader rcpputils rcutils ament_index_cpp)
  if(EXISTS /usr/include/${package})
    list(APPEND ros_header_dirs /usr/include/${package})
  endif()
endforeach()
# ROS 2 bags: SQLite and eProsima's Fast CDR.
find_package(SQLite3 REQUIRED)
find_package(fastcdr REQUIRED)
# MCAP: its chunks compressed with zstd or lz4 frames, its CRC-32 zlib's.
pkg_check_modules(MCAP_CODECS REQUIRED IMPORTED_TARGET libzstd liblz4 zlib)
# The bag libraries as one target, for this layer and for the tests that write bags.
add_library(driftlab_bag_libraries INTERFACE)
target_include_directories(driftlab_bag_libraries SYSTEM INTERFACE ${ros_header_dirs})
target_link_libraries(driftlab_bag_libraries INTERFACE ${ROSBAG_STORAGE_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY}
                      BZip2::BZip2 PkgConfig::ROSBAG SQLite::SQLite3 fastcdr PkgConfig::MCAP_CODECS)
target_link_libraries(driftlab_logs PRIVATE driftlab_bag_libraries)
