add_library(tacksim_policy params.cpp maze.cpp qlearning.cpp table_file.cpp)
target_include_directories(tacksim_policy PUBLIC ${PROJECT_SOURCE_DIR})
# std and yaml-cpp only (DESIGN.md §1): never Bullet, never sim/.
target_link_libraries(tacksim_policy PRIVATE yaml-cpp)
