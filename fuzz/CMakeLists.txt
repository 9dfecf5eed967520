# libFuzzer targets for the file readers (configure with CC=clang CXX=clang++
# -DTOPOPOSE_FUZZ=ON; .ci/run builds and runs them for a bounded time).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TOPOPOSE_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
# reader, its id in fuzz_reader.cpp, the extension of the scratch file.
set(readers rig depth_rig tree truth result model pcd ply image bvh volume)
set(ids rig 1 .yaml depth_rig 2 .yaml tree 3 .json truth 4 .json result 5 .json model 6 .json
        pcd 7 .pcd ply 8 .ply image 9 .png bvh 10 .bvh volume 11 .pcd)
foreach(r ${readers})
  list(FIND ids ${r} pos)
  math(EXPR pos "${pos} + 1")
  list(GET ids ${pos} id)
  math(EXPR pos "${pos} + 1")
  list(GET ids ${pos} ext)
  add_executable(fuzz_${r} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${r} PRIVATE TOPOPOSE_FUZZ_READER=${id}
    TOPOPOSE_FUZZ_EXT="${ext}")
  target_compile_options(fuzz_${r} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${r} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${r} PRIVATE topopose::io)
endforeach()
