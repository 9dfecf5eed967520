# Hull benchmark: visual hull time per frame of the synthetic human seen by
# 8 cameras of 640x480, for several grid sizes and thread counts.
if(TARGET topopose_synth)
  add_executable(bench_hull bench_hull.cpp)
  target_link_libraries(bench_hull PRIVATE topopose::hull topopose::synth benchmark::benchmark
                        Threads::Threads)
  topopose_set_warnings(bench_hull)
endif()
