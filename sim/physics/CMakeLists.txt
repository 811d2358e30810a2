# SPDX-License-Identifier: Apache-2.0
# CMake's FindBullet only finds the single-precision build and Bullet's own
# config file is broken on Debian 12; bullet-float64 gives the double build
# together with -DBT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_library(driftlab_physics STATIC
  physics_world.cpp
  robot_body.cpp
  wheel_encoders.cpp
  model_odometry_encoders.cpp
  drive_controller.cpp
  command_script.cpp
  sonar_ring.cpp
  laser_scanner.cpp
)
target_link_libraries(driftlab_physics PUBLIC driftlab_model PkgConfig::BULLET)
