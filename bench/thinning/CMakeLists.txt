# Thinning benchmark (a plain timing main) and the side-by-side comparison
# with scikit-image (compare_skimage.sh).
add_executable(bench_thinning bench_thinning.cpp)
target_include_directories(bench_thinning PRIVATE ${PROJECT_SOURCE_DIR}/tests/thinning)
target_link_libraries(bench_thinning PRIVATE topopose::thinning Threads::Threads)
if(TARGET topopose_synth)
  # Synthetic human hulls by inside tests; otherwise a stick figure of capsules.
  target_link_libraries(bench_thinning PRIVATE topopose::synth)
  target_compile_definitions(bench_thinning PRIVATE TOPOPOSE_BENCH_HAVE_SYNTH=1)
else()
  target_compile_definitions(bench_thinning PRIVATE TOPOPOSE_BENCH_HAVE_SYNTH=0)
endif()
topopose_set_warnings(bench_thinning)
