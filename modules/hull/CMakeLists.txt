# hull: voxel hulls from silhouettes (VisualHullSource), depth images
# (DepthHullSource) and point clouds (CloudVoxelizer), background
# segmentation of raw footage, and the post-processing every hull gets.
file(GLOB HULL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(hull
  SOURCES ${HULL_SOURCES}
  DEPS topopose::common_pcl opencv_core opencv_imgproc opencv_video Threads::Threads
       ${PCL_COMMON_LIBRARIES}
  PRIVATE_DEPS ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES})
