topopose_add_test(test_evaluation SOURCES test_evaluation.cpp DEPS topopose::evaluation)
