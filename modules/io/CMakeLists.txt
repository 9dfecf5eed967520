# io: every file reader and writer (rig, depth rig, model, tree, result,
# truth, PCD/PLY volumes). The only module that parses files.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(io
  SOURCES ${IO_SOURCES}
  DEPS topopose::common_pcl opencv_core opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json
       ${PCL_IO_LIBRARIES}
  PRIVATE_DEPS PkgConfig::LIBYAML)
target_include_directories(topopose_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
