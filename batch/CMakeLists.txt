# many episodes (DESIGN.md §1): threads and ordered streaming, resume, shards and merge, MPI
# ranks, sweeps, statistics with intervals. Depends on base and sim.
add_library(tacksim_batch STATIC runs.cpp stats.cpp batch.cpp sweep.cpp suite.cpp fleet_runs.cpp)
target_include_directories(tacksim_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_batch
  PUBLIC tacksim_sim nlohmann_json::nlohmann_json
  PRIVATE tacksim_base Threads::Threads)
if(TACKSIM_WITH_MPI)
  target_compile_definitions(tacksim_batch PRIVATE TACKSIM_WITH_MPI)
  target_link_libraries(tacksim_batch PRIVATE MPI::MPI_CXX)
endif()
