topopose_add_test(test_thinning_tables SOURCES test_topology_tables.cpp DEPS topopose::thinning)
