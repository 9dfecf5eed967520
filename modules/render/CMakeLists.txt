# render: offscreen pictures of a frame (hull, skeleton, data tree, labelled
# parts) with plain VTK, and the X display they need (an existing DISPLAY or
# a private Xvfb). The only module that links VTK rendering; VTK and X11
# headers stay in src/.
find_package(VTK REQUIRED COMPONENTS
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
  IOImage FiltersCore FiltersGeneral FiltersSources ImagingCore CommonCore CommonDataModel)
find_package(X11 REQUIRED)

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
topopose_add_module(render
  SOURCES ${RENDER_SOURCES}
  DEPS topopose::common
  PRIVATE_DEPS opencv_core opencv_imgcodecs opencv_imgproc
    VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation
    VTK::InteractionStyle VTK::IOImage VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersSources
    VTK::ImagingCore VTK::CommonCore VTK::CommonDataModel X11::X11)
# Registers the OpenGL2 and FreeType object factories: without it VTK's
# abstract render window and text renderer have no implementation.
target_include_directories(topopose_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS topopose_render
  MODULES VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
