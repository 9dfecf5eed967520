# evaluation: results scored against ground truth (FORMATS.md section 4,
# ALGORITHMS.md section 6): matching rate, false positives, per-part errors.
file(GLOB EVALUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(evaluation
  SOURCES ${EVALUATION_SOURCES}
  DEPS topopose::common topopose::io nlohmann_json::nlohmann_json)
