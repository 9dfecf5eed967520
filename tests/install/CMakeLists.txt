# The installed package as a PCL user meets it: `cmake --install` into a
# staging prefix, then each project of examples/ configured, built and run
# against it (examples/README.md), the pkg-config file and the staged tool;
# and the Debian package `cpack -G DEB` makes. Both install the build tree:
# one at a time.
add_test(NAME Install.ExamplesBuildAndRunAgainstTheStagedPackage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_against_install.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(Install.ExamplesBuildAndRunAgainstTheStagedPackage PROPERTIES
  LABELS install TIMEOUT 900 RESOURCE_LOCK build_install)

add_test(NAME Install.DebianPackageHasTheToolTheModelsAndItsDepends
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb)
set_tests_properties(Install.DebianPackageHasTheToolTheModelsAndItsDepends PROPERTIES
  LABELS install TIMEOUT 900 RESOURCE_LOCK build_install)
