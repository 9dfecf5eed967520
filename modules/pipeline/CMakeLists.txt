# pipeline: the method on one frame's hull (hull closings as hypotheses,
# thinning, data trees, alignment, the winner and its confidence), for the
# tool and for programs that link the stages.
file(GLOB PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(pipeline
  SOURCES ${PIPELINE_SOURCES}
  DEPS topopose::common topopose::hull topopose::thinning topopose::graph topopose::matching)
