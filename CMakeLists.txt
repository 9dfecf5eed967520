cmake_minimum_required(VERSION 3.16)
# C is required: Debian's VTK::mpi (pulled in by PCL) needs MPI_C.
project(topopose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOPOPOSE_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(TOPOPOSE_BUILD_BENCH "Build the benchmarks" ON)
option(TOPOPOSE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TOPOPOSE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TopoposeHelpers)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio video)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# libyaml parses rig and depth-rig files (OpenCV writes them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
# PCL: only the components the core needs; io for PCD/PLY files.
find_package(PCL REQUIRED COMPONENTS common io filters features registration sample_consensus)

# Where the shipped model files live, for the tool and the tests.
set(TOPOPOSE_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Real captures used by some tests (present in CI, absent on users' machines).
set(TOPOPOSE_SHARED_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared/data
    CACHE PATH "Folder of real captures for the tests that use them")

# Modules in dependency order: each only uses those listed before it.
foreach(m common io synth hull thinning graph matching pipeline sequence evaluation render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/modules/${m}/CMakeLists.txt)
    add_subdirectory(modules/${m})
  endif()
endforeach()
add_subdirectory(apps/topopose)

# The installed package: libraries, public headers, the tool and its models,
# a CMake package (find_package(topopose COMPONENTS ...)) and a pkg-config
# file. `cmake --install build --prefix DIR` stages it anywhere: every path in
# it is relative to DIR.
include(CMakePackageConfigHelpers)
get_property(TOPOPOSE_MODULE_LIST GLOBAL PROPERTY TOPOPOSE_MODULES)
set(TOPOPOSE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/topopose)
set(TOPOPOSE_INSTALL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/topopose/models)
install(EXPORT topoposeTargets NAMESPACE topopose:: DESTINATION ${TOPOPOSE_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/topoposeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/topoposeConfig.cmake
  INSTALL_DESTINATION ${TOPOPOSE_INSTALL_CMAKEDIR}
  PATH_VARS TOPOPOSE_INSTALL_MODELS_DIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/topoposeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/topoposeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/topoposeConfigVersion.cmake
        DESTINATION ${TOPOPOSE_INSTALL_CMAKEDIR})
# pkg-config: every module but render (VTK), dependents first, as a static
# link wants them; the prefix is found from the file's own place.
set(TOPOPOSE_PC_LIBS)
list(REVERSE TOPOPOSE_MODULE_LIST)
foreach(m IN LISTS TOPOPOSE_MODULE_LIST)
  if(NOT m STREQUAL "render")
    string(APPEND TOPOPOSE_PC_LIBS " -ltopopose_${m}")
  endif()
endforeach()
string(STRIP "${TOPOPOSE_PC_LIBS}" TOPOPOSE_PC_LIBS)
file(RELATIVE_PATH TOPOPOSE_PC_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" TOPOPOSE_PC_PREFIX "${TOPOPOSE_PC_PREFIX}")
configure_file(cmake/topopose.pc.in ${CMAKE_CURRENT_BINARY_DIR}/topopose.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/topopose.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(TOPOPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TOPOPOSE_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(TOPOPOSE_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# A Debian package of the whole install (`cpack -G DEB` in the build folder):
# topopose_<version>_<arch>.deb, installed by `apt-get install ./topopose_*.deb`.
# Depends: the shared libraries the tool links (dpkg-shlibdeps), and what it
# needs to draw without a display (a private Xvfb and Mesa's software GL).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME topopose)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "markerless motion-capture initialisation from 3D shape (tool, libraries, models)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "topopose developers")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "xvfb, xauth, libgl1-mesa-dri")
include(CPack)
