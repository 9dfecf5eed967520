topopose_add_test(test_synth
  SOURCES test_primitive.cpp test_subject.cpp test_render_rig.cpp test_bvh.cpp test_truth_io.cpp
          test_capture.cpp test_cli_synth.cpp
  DEPS topopose::synth topopose::io)
# The CLI tests run the topopose binary.
add_dependencies(test_synth topopose)
