add_library(tacksim_sim scene.cpp scene_io.cpp control.cpp episode.cpp output.cpp polar.cpp policy_bridge.cpp executor.cpp batch.cpp compare.cpp mocap_log.cpp csv.cpp)
target_include_directories(tacksim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_sim
  PUBLIC tacksim_models tacksim_policy Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::BULLET yaml-cpp OpenSSL::Crypto)
# Bullet's headers must agree with its libraries on precision: BT_USE_DOUBLE_PRECISION comes
# from bullet-float64.pc, and tests/sim/precision_test.cpp catches a mismatch.
