topopose_add_test(test_matching
  SOURCES test_alignment.cpp test_registration.cpp test_models.cpp test_hand.cpp
          test_cmd_match.cpp
  DEPS topopose::matching topopose::io topopose::synth)
