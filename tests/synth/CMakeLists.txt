topopose_add_test(test_synth
  SOURCES test_primitive.cpp test_subject.cpp test_render_rig.cpp test_bvh.cpp test_truth_io.cpp
          test_capture.cpp test_bvh_joints.cpp test_bvh_capture.cpp
          test_presets.cpp test_depth_sensor.cpp
  DEPS topopose::synth topopose::io)
# The `topopose synth` command: runs the binary.
topopose_add_test(test_cmd_synth SOURCES test_cli_synth.cpp DEPS topopose::common LABELS unit-vtk)
add_dependencies(test_cmd_synth topopose)
