# A PCL program that labels a person in a point cloud with topopose's stages,
# built against an installed topopose:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<topopose's install prefix>
#   cmake --build build && build/label_cloud body.pcd
cmake_minimum_required(VERSION 3.16)
project(label_cloud LANGUAGES C CXX)  # C: PCL's VTK dependency looks for MPI_C
set(CMAKE_CXX_STANDARD 17)

find_package(PCL REQUIRED COMPONENTS common io filters)
find_package(topopose 0.1 REQUIRED COMPONENTS io hull thinning graph matching)

add_executable(label_cloud label_cloud.cpp)
target_link_libraries(label_cloud PRIVATE
  topopose::io topopose::hull topopose::thinning topopose::graph topopose::matching
  ${PCL_LIBRARIES})
# The installed built-in models (human.json, hand.json, quadruped.json).
target_compile_definitions(label_cloud PRIVATE TOPOPOSE_MODELS="${topopose_MODELS_DIR}")
