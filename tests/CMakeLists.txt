find_package(GTest REQUIRED)
include(GoogleTest)

# one test program per source folder, mirroring the layout.
function(tacksim_test_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tacksim_sim tacksim_models GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TACKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TACKSIM_BINARY="$<TARGET_FILE:tacksim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

tacksim_test_program(models_tests
  models/foil_test.cpp models/hull_test.cpp models/hydrostatics_test.cpp models/wind_test.cpp
  models/boat_test.cpp)
tacksim_test_program(sim_tests
  sim/control_test.cpp sim/scene_test.cpp sim/episode_test.cpp sim/polar_test.cpp sim/precision_test.cpp
  sim/scenario_test.cpp sim/executor_test.cpp sim/batch_test.cpp sim/compare_test.cpp sim/mocap_log_test.cpp)
# the precision check reaches into Bullet itself.
target_link_libraries(sim_tests PRIVATE PkgConfig::BULLET)
tacksim_test_program(cli_tests cli/cli_test.cpp)
add_dependencies(cli_tests tacksim)
if(TACKSIM_WITH_MPI)
  target_compile_definitions(cli_tests PRIVATE TACKSIM_WITH_MPI)
endif()
tacksim_test_program(policy_tests policy/maze_test.cpp policy/qlearning_test.cpp)
target_link_libraries(policy_tests PRIVATE tacksim_policy)
tacksim_test_program(render_tests render/render_test.cpp)
target_link_libraries(render_tests PRIVATE tacksim_render opencv_imgproc)
# the CLI's video tests read the files back.
target_link_libraries(cli_tests PRIVATE opencv_core opencv_videoio)
