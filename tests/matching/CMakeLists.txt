topopose_add_test(test_matching
  SOURCES test_alignment.cpp
  DEPS topopose::matching topopose::io)
