# the tacksim command: one file per subcommand; each parses its flags, calls one library
# function with values and prints (DESIGN.md §1). The subcommands and the parser are a library
# (the command-line fuzzer parses with them); the executable is main.cpp on top.
add_library(tacksim_cli STATIC app.cpp flags.cpp plot.cpp drawn_track.cpp hold_cmd.cpp train_cmd.cpp run_cmd.cpp render_cmd.cpp
            polar_cmd.cpp batch_cmd.cpp suite_cmd.cpp fleet_cmd.cpp plot_cmd.cpp compare_cmd.cpp replay_cmd.cpp validate_cmd.cpp
            fit_cmd.cpp keys_cmd.cpp serve_cmd.cpp)
target_include_directories(tacksim_cli PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(tacksim_cli PRIVATE TACKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tacksim_cli PUBLIC CLI11::CLI11 tacksim_batch
                      PRIVATE tacksim_live tacksim_sim2real tacksim_sim tacksim_policy tacksim_models tacksim_base
                      tacksim_render_loader)

add_executable(tacksim main.cpp)
target_link_libraries(tacksim PRIVATE tacksim_cli tacksim_sim tacksim_base)
install(TARGETS tacksim RUNTIME DESTINATION bin)
# the pictures' script, found beside the executable once installed (cli/plot.cpp, PlotScript).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/tacksim_plot.py DESTINATION share/tacksim)
if(TACKSIM_WITH_MPI)
  # main() joins an MPI job when launched by mpirun; batch/ does the rest.
  target_compile_definitions(tacksim PRIVATE TACKSIM_WITH_MPI)
  target_link_libraries(tacksim PRIVATE MPI::MPI_CXX)
endif()
