# Benchmarks (Google Benchmark and side-by-side comparisons): they print
# figures, they are not tests. One folder per stage.
find_package(benchmark REQUIRED)
foreach(d hull thinning graph matching sequence pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
