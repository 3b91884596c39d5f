# real logs (DESIGN.md §1): Motive/Vicon/plain import with the capture mapping and cleaning,
# track metrics, comparison, replay, validation campaigns and calibration (NLopt). Depends on base, models and sim.
add_library(tacksim_sim2real STATIC mocap_log.cpp log_formats.cpp metrics.cpp compare.cpp replay.cpp validate.cpp fit.cpp fit_definition.cpp motion_stats.cpp)
target_include_directories(tacksim_sim2real PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tacksim_sim2real
  PUBLIC tacksim_sim nlohmann_json::nlohmann_json
  PRIVATE tacksim_base tacksim_models yaml-cpp NLopt::nlopt)
