# synth: synthetic subjects with ground truth, virtual rigs, exact silhouettes.
file(GLOB SYNTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(synth
  SOURCES ${SYNTH_SOURCES}
  DEPS topopose::common topopose::io opencv_core opencv_imgcodecs)
