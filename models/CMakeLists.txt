# pure force models and plane geometry on Eigen types (DESIGN.md §1): base and Eigen only.
add_library(tacksim_models STATIC param.cpp foil.cpp hull.cpp hydrostatics.cpp wind.cpp boat.cpp geometry.cpp)
target_include_directories(tacksim_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_models PUBLIC Eigen3::Eigen PRIVATE tacksim_base)
