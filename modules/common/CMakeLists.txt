# common: VoxelGrid, camera and rig math, data trees, errors, threads, atomic
# file writes. No PCL: matching and the other modules that only need these
# types do not inherit PCL through it.
file(GLOB COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM COMMON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/voxel_grid_pcl.cpp)
topopose_add_module(common
  SOURCES ${COMMON_SOURCES}
  DEPS Eigen3::Eigen Threads::Threads)

# common_pcl: a VoxelGrid to and from a pcl::PointCloud<pcl::PointXYZ>
# (topopose/common/voxel_grid_pcl.h), for the stages that exchange clouds.
topopose_add_module(common_pcl
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/voxel_grid_pcl.cpp
  DEPS topopose::common ${PCL_COMMON_LIBRARIES})
target_include_directories(topopose_common_pcl SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
