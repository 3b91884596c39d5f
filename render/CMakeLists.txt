# off-screen OpenGL through OSMesa only (never -lGL before it: STYLE.md), images and video
# through OpenCV. Depends on base and on sim/'s plain snapshot header alone (DESIGN.md §1).
#
# A shared library that the executable does not link but loads with dlopen when a picture is
# asked for (render/module.h): OSMesa and OpenCV bring some 240 shared libraries whose loading
# would cost every tacksim command a quarter of a second. Tests and benchmarks link it directly.
add_library(tacksim_render SHARED renderer.cpp hud.cpp video_sink.cpp module.cpp)
target_include_directories(tacksim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_render
  PUBLIC Eigen3::Eigen opencv_core Threads::Threads
  PRIVATE PkgConfig::OSMESA opencv_imgproc opencv_imgcodecs opencv_videoio)
# beside the executable, where the loader looks first.
set_target_properties(tacksim_render PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/cli)
install(TARGETS tacksim_render LIBRARY DESTINATION lib)

# the executable's side: finding and loading the module, and recording runs through it; no
# OpenCV, no OSMesa.
add_library(tacksim_render_loader STATIC module_loader.cpp recorder.cpp)
target_include_directories(tacksim_render_loader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_render_loader PUBLIC Eigen3::Eigen PRIVATE tacksim_base ${CMAKE_DL_LIBS})
target_compile_definitions(tacksim_render_loader PRIVATE
  TACKSIM_RENDER_MODULE_BUILD_PATH="$<TARGET_FILE:tacksim_render>")
add_dependencies(tacksim_render_loader tacksim_render)
