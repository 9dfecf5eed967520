add_executable(bench_matching bench_alignment.cpp)
target_link_libraries(bench_matching PRIVATE topopose::matching topopose::io benchmark::benchmark)
target_compile_definitions(bench_matching PRIVATE TOPOPOSE_DATA_DIR="${TOPOPOSE_DATA_DIR}")
topopose_set_warnings(bench_matching)
