# the scene and its loader, the Bullet world and the closed-loop episode, control, the policy
# executor, polar, and the bridge to render/'s snapshots (DESIGN.md §1). The only folder that
# includes Bullet.
add_library(tacksim_sim STATIC scene.cpp scene_io.cpp scene_overrides.cpp control.cpp episode.cpp episode_world.cpp bullet_world.cpp output.cpp polar.cpp
            policy_bridge.cpp executor.cpp pool_view.cpp fleet.cpp)
target_include_directories(tacksim_sim PUBLIC ${PROJECT_SOURCE_DIR})
# Eigen and JSON appear in sim/'s own headers; the rest stays inside.
target_link_libraries(tacksim_sim
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE tacksim_base tacksim_models tacksim_policy PkgConfig::BULLET yaml-cpp OpenSSL::Crypto)
# Bullet's headers must agree with its libraries on precision: BT_USE_DOUBLE_PRECISION comes
# from bullet-float64.pc, and tests/sim/precision_test.cpp catches a mismatch.
