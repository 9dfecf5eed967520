# The pictures and the display they need: a library test (synthetic scene,
# in-process and in child processes with DISPLAY unset / dead / working) and
# a test of the `topopose render` command.
topopose_add_test(test_render
  SOURCES test_render.cpp test_display.cpp
  DEPS topopose::render opencv_core opencv_imgcodecs
  LABELS render)
target_include_directories(test_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

topopose_add_test(test_render_cli
  SOURCES test_render_cli.cpp
  DEPS topopose::render topopose::io opencv_core opencv_imgcodecs
  LABELS render)
target_include_directories(test_render_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_render_cli topopose)

topopose_add_test(test_timeline
  SOURCES test_timeline.cpp
  DEPS topopose::render topopose::io opencv_core opencv_imgcodecs
  LABELS render)
target_include_directories(test_timeline SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_timeline topopose)
