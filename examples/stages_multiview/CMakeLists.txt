# A multi-view capture through topopose's stages one by one, saving the
# skeleton as a PCD and a picture of the result, built against an installed
# topopose:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<topopose's install prefix>
#   cmake --build build && build/stages_multiview capture/rig.yaml 0 out
cmake_minimum_required(VERSION 3.16)
project(stages_multiview LANGUAGES C CXX)  # C: PCL's VTK dependency looks for MPI_C
set(CMAKE_CXX_STANDARD 17)

find_package(topopose 0.1 REQUIRED COMPONENTS io hull thinning graph matching render)

add_executable(stages_multiview stages_multiview.cpp)
target_link_libraries(stages_multiview PRIVATE
  topopose::io topopose::hull topopose::thinning topopose::graph topopose::matching topopose::render)
target_compile_definitions(stages_multiview PRIVATE TOPOPOSE_MODELS="${topopose_MODELS_DIR}")
