# Hand-made skeletons with known trees (fast, no other stage needed).
topopose_add_test(test_skeleton_graph
  SOURCES test_skeleton_graph.cpp
  DEPS topopose::graph)

# The `topopose tree` command on small volumes.
if(TARGET topopose_io)
  topopose_add_test(test_cmd_tree
    SOURCES test_cmd_tree.cpp
    DEPS topopose::graph topopose::io
    LABELS unit-vtk)
  add_dependencies(test_cmd_tree topopose)
endif()

# End to end on synthetic subjects: needs the synth, hull and thinning stages.
if(TARGET topopose_synth AND TARGET topopose_hull AND TARGET topopose_thinning)
  topopose_add_test(test_graph_synthetic
    SOURCES test_graph_synthetic.cpp
    DEPS topopose::graph topopose::synth topopose::hull topopose::thinning
    LABELS unit synthetic)
endif()
