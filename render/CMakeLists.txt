# off-screen OpenGL through OSMesa only (never -lGL before it: STYLE.md), images and video
# through OpenCV. Depends on nothing of tacksim's but its own plain snapshot types.
add_library(tacksim_render renderer.cpp)
target_include_directories(tacksim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_render
  PUBLIC Eigen3::Eigen opencv_core Threads::Threads
  PRIVATE PkgConfig::OSMESA opencv_imgproc opencv_imgcodecs opencv_videoio)
