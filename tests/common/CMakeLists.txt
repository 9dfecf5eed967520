topopose_add_test(test_common SOURCES test_voxel_grid.cpp test_camera.cpp test_distance_transform.cpp
  test_parallel.cpp
  DEPS topopose::common_pcl opencv_core opencv_calib3d)
target_include_directories(test_common SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
