topopose_add_test(test_thinning_tables SOURCES test_topology_tables.cpp DEPS topopose::thinning)
topopose_add_test(test_thinning SOURCES test_thinning.cpp DEPS topopose::thinning)
