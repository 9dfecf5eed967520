topopose_add_test(test_sequence SOURCES test_identity_tracking.cpp DEPS topopose::sequence)
