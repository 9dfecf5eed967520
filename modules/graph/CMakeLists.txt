# graph: skeleton voxel kinds and the data tree (ALGORITHMS.md section 3),
# plain functions plus the pcl::Feature-style SkeletonGraphEstimation.
file(GLOB GRAPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(graph
  SOURCES ${GRAPH_SOURCES}
  DEPS topopose::common_pcl ${PCL_FEATURES_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
