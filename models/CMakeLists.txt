add_library(tacksim_models param.cpp foil.cpp hull.cpp hydrostatics.cpp wind.cpp boat.cpp)
target_include_directories(tacksim_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_models PUBLIC Eigen3::Eigen)
