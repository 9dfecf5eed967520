# matching: model trees against data trees (homeomorphic alignment,
# constraints, between disambiguation) -> labelled parts.
file(GLOB MATCHING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(matching
  SOURCES ${MATCHING_SOURCES}
  DEPS topopose::common)
