find_package(GTest REQUIRED)
include(GoogleTest)

# one test program per source folder, mirroring the layout; each links only the library it tests
# (DESIGN.md §1), and the cli's tests run the built command.
function(tacksim_test_program name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    TACKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TACKSIM_BINARY="$<TARGET_FILE:tacksim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

tacksim_test_program(base_tests tacksim_base base/base_test.cpp base/outputs_test.cpp)
tacksim_test_program(models_tests tacksim_models
  models/foil_test.cpp models/hull_test.cpp models/hydrostatics_test.cpp models/wind_test.cpp
  models/boat_test.cpp models/geometry_test.cpp)
tacksim_test_program(policy_tests tacksim_policy policy/maze_test.cpp policy/qlearning_test.cpp policy/moving_test.cpp)
tacksim_test_program(sim_tests tacksim_sim
  sim/control_test.cpp sim/scene_test.cpp sim/episode_test.cpp sim/polar_test.cpp sim/precision_test.cpp
  sim/scenario_test.cpp sim/executor_test.cpp sim/determinism_test.cpp sim/free_steps_test.cpp
  sim/output_test.cpp sim/moving_obstacle_test.cpp)
# the precision check reaches into Bullet itself.
target_link_libraries(sim_tests PRIVATE PkgConfig::BULLET)
tacksim_test_program(batch_tests tacksim_batch batch/batch_test.cpp batch/suite_test.cpp batch/fleet_test.cpp)
tacksim_test_program(sim2real_tests tacksim_sim2real
  sim2real/metrics_test.cpp sim2real/mocap_log_test.cpp sim2real/replay_test.cpp sim2real/fit_test.cpp
  sim2real/motion_stats_test.cpp)
tacksim_test_program(live_tests tacksim_live live/protocol_test.cpp live/session_test.cpp live/server_test.cpp)
target_link_libraries(live_tests PRIVATE tacksim_sim tacksim_policy PkgConfig::ZMQ)
tacksim_test_program(render_tests tacksim_render render/render_test.cpp)
target_link_libraries(render_tests PRIVATE opencv_imgproc tacksim_render_loader)
tacksim_test_program(cli_tests nlohmann_json::nlohmann_json cli/cli_test.cpp cli/sim2real_cli_test.cpp
  cli/hostile_input_test.cpp cli/outputs_cli_test.cpp)
add_dependencies(cli_tests tacksim)
if(TACKSIM_WITH_MPI)
  target_compile_definitions(cli_tests PRIVATE TACKSIM_WITH_MPI)
endif()
# the CLI's video tests read the files back.
target_link_libraries(cli_tests PRIVATE opencv_core opencv_videoio)
# the fuzz corpora through the harnesses' bodies (fuzz/harnesses.h), without libFuzzer.
tacksim_test_program(fuzz_tests tacksim_fuzz fuzz/corpus_test.cpp)
# the layout itself: every #include of every source file against DESIGN.md §1's table.
tacksim_test_program(layout_tests GTest::gtest layout/include_rule_test.cpp)
# the documentation: every command in README.md and docs/ runs as written, after the main command.
set(tacksim_doc_test_args --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
if(TACKSIM_WITH_MPI)
  list(APPEND tacksim_doc_test_args --with-mpi)
endif()
if(TACKSIM_SANITIZE)
  list(APPEND tacksim_doc_test_args --no-module)
endif()
add_test(NAME docs.EveryDocumentedCommandRunsAsWritten
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_commands_test.py ${tacksim_doc_test_args})
set_tests_properties(docs.EveryDocumentedCommandRunsAsWritten PROPERTIES TIMEOUT 900)
add_test(NAME docs.TheSampleDataIsWhatTheGeneratorWrites
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/sample_data_test.py
                 --source ${PROJECT_SOURCE_DIR} --tacksim $<TARGET_FILE:tacksim>)
# tools/import_lab_logs.py (pytest; skips without openpyxl).
add_test(NAME tools.import_lab_logs
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_import_lab_logs.py)
set_tests_properties(tools.import_lab_logs PROPERTIES TIMEOUT 300 ENVIRONMENT
  "PYTHONDONTWRITEBYTECODE=1;TACKSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# import tacksim: pytest, one ctest entry per file (tests/python/conftest.py). Under the
# sanitizers the interpreter runs with GCC's ASan and UBSan preloaded (the module is built with
# them), leaks unreported (CPython keeps its objects at exit by design); the install test, which
# runs pip and a fresh interpreter, is left to the plain build.
if(TACKSIM_BUILD_PYTHON AND NOT TACKSIM_FUZZ)
  set(tacksim_python_parts env vec scene remote misuse conventions check_env)
  set(tacksim_python_env "")
  if(TACKSIM_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_so OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_so OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE stdcxx_so OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(tacksim_python_env "LD_PRELOAD=${asan_so}:${ubsan_so}:${stdcxx_so};ASAN_OPTIONS=detect_leaks=0:intercept_tls_get_addr=0;TACKSIM_SANITIZED=1;")
  else()
    # the deep baseline's torch is not built for ASan's preloaded runtime: its smoke run is in the
    # plain build's suite only
    list(APPEND tacksim_python_parts install deep_baseline)
  endif()
  foreach(part ${tacksim_python_parts})
    add_test(NAME python.${part}
             COMMAND ${TACKSIM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${part}.py)
    set_tests_properties(python.${part} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "${tacksim_python_env}PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;TACKSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};TACKSIM_BINARY=$<TARGET_FILE:tacksim>;TACKSIM_LIVE_CLIENT=$<TARGET_FILE:live_client>;TACKSIM_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endif()
