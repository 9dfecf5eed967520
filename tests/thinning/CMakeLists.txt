topopose_add_test(test_thinning_tables SOURCES test_topology_tables.cpp DEPS topopose::thinning)
topopose_add_test(test_thinning SOURCES test_thinning.cpp test_topological_thinning.cpp
  DEPS topopose::thinning)
# Runs the topopose binary: build it first.
topopose_add_test(test_skeletonize_cli SOURCES test_skeletonize_cli.cpp
  DEPS topopose::thinning topopose::io LABELS unit-vtk)
add_dependencies(test_skeletonize_cli topopose)
