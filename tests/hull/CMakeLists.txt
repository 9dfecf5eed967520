# Hull tests: post-processing, visual / depth / cloud hulls on exact small
# cases and synthetic subjects, bad input, and the real captures (label data).
set(HULL_TEST_DEPS topopose::hull topopose::io topopose::common)
set(HULL_SYNTH_DEPS)
if(TARGET topopose_synth)
  set(HULL_SYNTH_DEPS topopose::synth)
endif()
topopose_add_test(test_hull
  SOURCES test_postprocess.cpp test_visual_hull.cpp test_depth_cloud.cpp test_background.cpp
  DEPS ${HULL_TEST_DEPS})
if(TARGET topopose_synth)
  topopose_add_test(test_hull_synth
    SOURCES test_synth_hull.cpp
    DEPS ${HULL_TEST_DEPS} ${HULL_SYNTH_DEPS})
endif()
topopose_add_test(test_hull_data
  SOURCES test_hull_data.cpp
  DEPS ${HULL_TEST_DEPS}
  LABELS data)
topopose_add_test(test_cmd_hull
  SOURCES test_cmd_hull.cpp
  DEPS ${HULL_TEST_DEPS}
  LABELS app)
add_dependencies(test_cmd_hull topopose)
