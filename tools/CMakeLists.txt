find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)

add_executable(driftlab driftlab.cpp bench.cpp)
target_link_libraries(driftlab PRIVATE driftlab_sim Threads::Threads)
target_link_libraries(driftlab PRIVATE CLI11::CLI11)
