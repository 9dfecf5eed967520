# common: VoxelGrid, camera and rig math, data trees, errors.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(common
  SOURCES ${COMMON_SOURCES}
  DEPS Eigen3::Eigen Threads::Threads ${PCL_COMMON_LIBRARIES})
target_include_directories(topopose_common SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
