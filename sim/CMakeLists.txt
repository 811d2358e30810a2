find_package(PkgConfig REQUIRED)
# CMake's FindBullet only finds the single-precision build and Bullet's own
# config file is broken on Debian 12; bullet-float64 gives the double build
# together with -DBT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)

add_library(driftlab_sim STATIC
  config_error.cpp
  yaml_reader.cpp
  world_description.cpp
  world_artifacts.cpp
  world_map.cpp
  robot_description.cpp
  physics_world.cpp
  robot_body.cpp
  wheel_encoders.cpp
  model_odometry_encoders.cpp
  drive_controller.cpp
  command_script.cpp
  scenario_overrides.cpp
  scenario.cpp
  expectations.cpp
  run_recorder.cpp
  resident_memory.cpp
  scenario_runner.cpp
  run_snapshot.cpp
  log_text.cpp
  odometry_log.cpp
  truth_log.cpp
  sonar_log.cpp
  log_replay.cpp
  odometry_fit.cpp
  umbmark_runner.cpp
  json_text.cpp
  run_folder.cpp
  sweep_plan.cpp
  sweep_record.cpp
  sweep_aggregate.cpp
  sweep_expectations.cpp
  sweep_executor.cpp
  sweep_folder.cpp
  sweep_compare.cpp
  odometry_calibration.cpp
  sonar_ring.cpp
  png_writer.cpp
  text_rasterizer.cpp
  snapshot_renderer.cpp
)
target_include_directories(driftlab_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(driftlab_sim
  PUBLIC driftlab_estimators PkgConfig::BULLET
  PRIVATE yaml-cpp urdfdom::urdfdom_model PkgConfig::TINYXML PkgConfig::OSMESA PkgConfig::FREETYPE PkgConfig::PNG)
