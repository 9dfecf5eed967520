# Data-tree benchmark: buildTree (skeleton -> tree, cycle breaking, limb
# tips) on the skeletons of synthetic visual hulls at several grid sizes.
if(TARGET topopose_synth AND TARGET topopose_hull AND TARGET topopose_thinning)
  add_executable(bench_tree bench_tree.cpp)
  target_link_libraries(bench_tree PRIVATE topopose::graph topopose::thinning topopose::hull
                        topopose::synth benchmark::benchmark Threads::Threads)
  topopose_set_warnings(bench_tree)
endif()
