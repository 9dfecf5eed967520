# The topopose command-line tool, in two executables built from the same
# sources, so that the commands that draw nothing start fast
# (docs/ARCHITECTURE.md, "The tool: two executables"):
#  - topopose, the front end: the command list and --help and the
#    commands whose code needs neither pcl_io, OpenCV's codecs and video,
#    VTK nor the GL stack; linked with --as-needed, so that those libraries,
#    which the modules' link interfaces name, are not even loaded;
#  - topopose-full: every command. The front end replaces itself with it
#    (execv, same argv) for the other commands. It lives next to the front
#    end in the build tree and in libexec/topopose once installed, with the
#    render plugin topopose-render.so, which it loads to draw a picture.
# main.cpp and command_list.cpp (every command's name and help) are the
# front of both; then the light commands and what they use.
set(LIGHT_SOURCES main.cpp command_list.cpp
    cmd_match.cpp cmd_models.cpp cmd_export.cpp cmd_track.cpp
    batch.cpp matching_options.cpp model_spec.cpp track_job.cpp)
list(TRANSFORM LIGHT_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
# Compiled once, linked into both executables.
add_library(topopose_app_light OBJECT ${LIGHT_SOURCES})
target_include_directories(topopose_app_light PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(topopose_app_light PUBLIC topopose::common topopose::io topopose::matching
  topopose::sequence topopose::evaluation topopose::synth CLI11::CLI11 Threads::Threads)
target_compile_definitions(topopose_app_light PRIVATE TOPOPOSE_DATA_DIR="${TOPOPOSE_DATA_DIR}")
topopose_set_warnings(topopose_app_light)

# The full tool: the light commands plus every other cmd_<name>.cpp.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${LIGHT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/front_end.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render_plugin.cpp)
add_executable(topopose-full ${APP_SOURCES})
set(APP_MODULES)
foreach(m common common_pcl io synth hull thinning graph matching pipeline sequence evaluation render)
  if(TARGET topopose_${m})
    list(APPEND APP_MODULES topopose::${m})
  endif()
endforeach()
target_link_libraries(topopose-full PRIVATE topopose_app_light ${APP_MODULES} CLI11::CLI11 Threads::Threads
  ${CMAKE_DL_LIBS})
target_compile_definitions(topopose-full PRIVATE TOPOPOSE_DATA_DIR="${TOPOPOSE_DATA_DIR}"
  TOPOPOSE_RENDER_PLUGIN_NAME="$<TARGET_FILE_NAME:topopose-render>")
target_link_options(topopose-full PRIVATE LINKER:--as-needed)
topopose_set_warnings(topopose-full)

# The render plugin: the full tool draws through it (render_loader.cpp), so
# that VTK's OpenGL rendering and Mesa's libGL are loaded only by a command
# that draws a picture (libX11 comes with OpenCV's videoio anyway). The
# static modules inside it keep their symbols to themselves.
add_library(topopose-render MODULE ${CMAKE_CURRENT_SOURCE_DIR}/render_plugin.cpp)
set_target_properties(topopose-render PROPERTIES PREFIX "")
target_include_directories(topopose-render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(topopose-render PRIVATE topopose::render)
target_link_options(topopose-render PRIVATE LINKER:--as-needed LINKER:--exclude-libs,ALL
  LINKER:--no-undefined)
topopose_set_warnings(topopose-render)
add_dependencies(topopose-full topopose-render)

# The front end. Where the full tool is installed, seen from bin/.
set(TOPOPOSE_FULL_TOOL_INSTALL_DIR ${CMAKE_INSTALL_LIBEXECDIR}/topopose)
file(RELATIVE_PATH FULL_TOOL_REL_DIR /${CMAKE_INSTALL_BINDIR} /${TOPOPOSE_FULL_TOOL_INSTALL_DIR})
add_executable(topopose ${CMAKE_CURRENT_SOURCE_DIR}/front_end.cpp)
target_link_libraries(topopose PRIVATE topopose_app_light)
target_compile_definitions(topopose PRIVATE TOPOPOSE_FULL_TOOL_NAME="topopose-full"
  TOPOPOSE_FULL_TOOL_REL_DIR="${FULL_TOOL_REL_DIR}")
target_link_options(topopose PRIVATE LINKER:--as-needed)
topopose_set_warnings(topopose)
# Whatever runs `topopose` (the tests, the benches) needs both.
add_dependencies(topopose topopose-full)

install(TARGETS topopose RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS topopose-full RUNTIME DESTINATION ${TOPOPOSE_FULL_TOOL_INSTALL_DIR})
install(TARGETS topopose-render LIBRARY DESTINATION ${TOPOPOSE_FULL_TOOL_INSTALL_DIR})
# The tool finds them at ../share/topopose/models from bin/ (../../share
# from libexec/topopose).
install(DIRECTORY ${TOPOPOSE_DATA_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/topopose)
