topopose_add_test(test_matching
  SOURCES test_alignment.cpp test_registration.cpp test_models.cpp test_hand.cpp
    test_hypothesis_selection.cpp
  DEPS topopose::matching topopose::io topopose::synth)
# The `topopose match` and `models` commands: runs the binary (label
# unit-vtk: the tool loads VTK, whose allocations live as long as the process).
topopose_add_test(test_cmd_match SOURCES test_cmd_match.cpp
  DEPS topopose::matching topopose::io LABELS unit-vtk)
add_dependencies(test_cmd_match topopose)
