# the fuzz harnesses (issue 15): their bodies are a library that the libFuzzer programs and the
# corpus test (tests/fuzz/) share; the programs are built with -DTACKSIM_FUZZ=ON under clang
# (scripts/fuzz.sh), the library in every build.
add_library(tacksim_fuzz STATIC harnesses.cpp)
target_include_directories(tacksim_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(tacksim_fuzz PRIVATE TACKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tacksim_fuzz PUBLIC tacksim_live tacksim_cli tacksim_sim2real tacksim_batch tacksim_sim tacksim_policy tacksim_base)

if(TACKSIM_FUZZ)
  foreach(h scene log qtable runs_csv manifest command_line live_message)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE tacksim_fuzz)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
