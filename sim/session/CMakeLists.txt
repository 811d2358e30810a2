# SPDX-License-Identifier: Apache-2.0
add_library(driftlab_session STATIC
  estimation_setup.cpp
  estimator_factory.cpp
  estimation_session.cpp
  expectations.cpp
  run_folder.cpp
  owned_folder.cpp
  snapshot_settings.cpp
)
target_link_libraries(driftlab_session PUBLIC driftlab_model driftlab_estimator_types)
