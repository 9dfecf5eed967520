# Helper functions shared by every module, test and app of topopose.
include(GNUInstallDirs)

# Warnings as errors for our own targets only (never for PCL/VTK headers,
# which are included as SYSTEM by their imported targets).
function(topopose_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-deprecated-declarations)
  if(NOT TOPOPOSE_FUZZ)
    # The fuzz build uses clang, whose extra warnings must not stop it.
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(TOPOPOSE_FUZZ)
    # Coverage for the fuzzer in our own libraries.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
  if(TOPOPOSE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# topopose_add_module(<name> SOURCES <src...> DEPS <targets...> [PRIVATE_DEPS <targets...>])
# Creates the library target topopose_<name> (alias topopose::<name>) whose
# public headers are modules/<name>/include/topopose/<name>/*.h.
function(topopose_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target topopose_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(topopose::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  # Installed as topopose::<name> (cmake/topoposeConfig.cmake.in).
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  topopose_set_warnings(${target})
  install(TARGETS ${target} EXPORT topoposeTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY TOPOPOSE_MODULES ${name})
endfunction()

# topopose_add_test(<name> SOURCES <src...> DEPS <targets...> [LABELS <labels...>])
# A gtest executable registered with ctest through gtest_discover_tests.
# Labels (default: unit): unit (CI runs them under ASan + UBSan, with leak
# checking), unit-vtk (unit tests that start the topopose tool, whose VTK,
# Mesa and OpenCV libraries keep allocations for the life of the process: CI
# runs them under ASan + UBSan without leak checking; `ctest -L unit` takes
# a regular expression, so it runs both), e2e, render, data, app. One label
# a test: gtest_discover_tests flattens the list of its properties, so a
# second label would become a property of its own.
function(topopose_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    TOPOPOSE_DATA_DIR="${TOPOPOSE_DATA_DIR}"
    TOPOPOSE_SHARED_DATA_DIR="${TOPOPOSE_SHARED_DATA_DIR}"
    TOPOPOSE_BINARY="$<TARGET_FILE:topopose>")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(TOPOPOSE_SANITIZE)
    # Sanitized runs are 3-10x slower: tests may use smaller inputs under it.
    target_compile_definitions(${name} PRIVATE TOPOPOSE_SANITIZED=1)
  endif()
  topopose_set_warnings(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()
