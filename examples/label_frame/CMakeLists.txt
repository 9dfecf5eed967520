# The whole method on one cloud with pipeline::FramePipeline, built against an
# installed topopose:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<topopose's install prefix>
#   cmake --build build && build/label_frame body.pcd
cmake_minimum_required(VERSION 3.16)
project(label_frame LANGUAGES C CXX)  # C: PCL's VTK dependency looks for MPI_C
set(CMAKE_CXX_STANDARD 17)

find_package(topopose 0.1 REQUIRED COMPONENTS io hull pipeline)

add_executable(label_frame label_frame.cpp)
target_link_libraries(label_frame PRIVATE topopose::io topopose::hull topopose::pipeline)
target_compile_definitions(label_frame PRIVATE TOPOPOSE_MODELS="${topopose_MODELS_DIR}")
