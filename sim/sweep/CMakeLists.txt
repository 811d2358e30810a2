# SPDX-License-Identifier: Apache-2.0
add_library(driftlab_sweep STATIC
  sweep_plan.cpp
  sweep_record.cpp
  sweep_aggregate.cpp
  sweep_expectations.cpp
  sweep_worker_pool.cpp
  sweep_executor.cpp
  sweep_folder.cpp
  sweep_compare.cpp
  sweep_scenarios.cpp
  shard_merge.cpp
)
target_link_libraries(driftlab_sweep PUBLIC driftlab_run)
