add_executable(bench_sequence bench_tracking.cpp)
target_link_libraries(bench_sequence PRIVATE topopose::sequence benchmark::benchmark)
topopose_set_warnings(bench_sequence)
