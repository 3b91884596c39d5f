# tacksim serve (DESIGN.md §1, docs/live.md): the pool behind a ZeroMQ socket, lock-step and real
# time; versioned JSON messages. Depends on base and sim, never render.
add_library(tacksim_live STATIC protocol.cpp session.cpp server.cpp)
target_include_directories(tacksim_live PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_live
  PUBLIC tacksim_sim nlohmann_json::nlohmann_json
  PRIVATE tacksim_base tacksim_policy PkgConfig::ZMQ)
