find_package(GTest REQUIRED)
include(GoogleTest)
# One folder per module plus end-to-end tests; each folder that exists is built.
foreach(d common io synth hull thinning graph matching pipeline sequence evaluation render app install docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
