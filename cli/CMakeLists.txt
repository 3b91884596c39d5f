add_executable(tacksim main.cpp)
target_include_directories(tacksim PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tacksim PRIVATE tacksim_sim tacksim_models CLI11::CLI11)
install(TARGETS tacksim RUNTIME DESTINATION bin)
