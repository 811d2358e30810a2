# SPDX-License-Identifier: Apache-2.0
# The estimator types a config names: each type's settings reader and factory
# (a file pair a type), and their registry. Below the session, which makes
# every estimator through it.
add_library(driftlab_estimator_types STATIC
  estimator_types.cpp
  odometry_belief.cpp
  dead_reckoning_type.cpp
  gaussian_type.cpp
  samples_type.cpp
  mcl_type.cpp
  plugin_type.cpp
  process_type.cpp
  python_type.cpp
)
target_link_libraries(driftlab_estimator_types PUBLIC driftlab_model driftlab_external)
