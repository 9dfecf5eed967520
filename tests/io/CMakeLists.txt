file(GLOB IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
topopose_add_test(test_io SOURCES ${IO_TESTS} DEPS topopose::io)
