add_library(tacksim_policy STATIC params.cpp maze.cpp moving.cpp qlearning.cpp table_file.cpp)
target_include_directories(tacksim_policy PUBLIC ${PROJECT_SOURCE_DIR})
# base and yaml-cpp only (DESIGN.md §1): never Bullet, never sim/.
target_link_libraries(tacksim_policy PRIVATE tacksim_base yaml-cpp)
