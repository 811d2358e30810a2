# estimators/ must build and be usable without Bullet, urdfdom, yaml-cpp or
# OSMesa (DESIGN.md §2): its sources may include only the standard library,
# Eigen and each other. Run by ctest as `cmake -P`.
file(GLOB sources "${SOURCE_DIR}/estimators/*.h" "${SOURCE_DIR}/estimators/*.cpp")
set(failures "")
foreach(source ${sources})
  file(STRINGS "${source}" includes REGEX "^#include")
  foreach(line ${includes})
    if(line MATCHES "^#include \"estimators/" OR line MATCHES "^#include <Eigen/" OR line MATCHES "^#include <[a-z_]+>$")
      continue()
    endif()
    string(APPEND failures "\n  ${source}: ${line}")
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "estimators/ may include only the standard library, Eigen and estimators/:${failures}")
endif()
list(LENGTH sources count)
message(STATUS "estimators/: ${count} files include only the standard library, Eigen and each other")
