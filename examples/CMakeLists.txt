# examples/live_client: a lock-step client of tacksim serve that uses nothing of tacksim's (docs/live.md).
add_executable(live_client live_client.cpp)
target_include_directories(live_client PRIVATE ${CPPZMQ_INCLUDE_DIR})
target_link_libraries(live_client PRIVATE PkgConfig::ZMQ nlohmann_json::nlohmann_json)
