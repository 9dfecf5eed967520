# sequence: passes over a run's frames (identities of the symmetric parts
# kept from frame to frame).
file(GLOB SEQUENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(sequence
  SOURCES ${SEQUENCE_SOURCES}
  DEPS topopose::common)
