find_package(benchmark REQUIRED)
add_executable(bench_physics bench_physics.cpp)
target_link_libraries(bench_physics PRIVATE tacksim_sim tacksim_models benchmark::benchmark PkgConfig::BULLET)
target_compile_definitions(bench_physics PRIVATE TACKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
