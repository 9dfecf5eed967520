# thinning: topology look-up tables over the 2^26 configurations of a
# 26-neighbourhood, ACK3a curvilinear thinning on critical kernels, and its
# pcl::Filter-style wrapper TopologicalThinning<PointT>.
file(GLOB THINNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(thinning
  SOURCES ${THINNING_SOURCES}
  DEPS topopose::common_pcl ${PCL_FILTERS_LIBRARIES} Threads::Threads)
