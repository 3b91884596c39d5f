# std-only foundations (DESIGN.md §1): the bad-input error and its location, files written
# all-or-nothing, CSV reading, number formatting, angles, the progress line, a parallel loop, quantiles,
# "did you mean".
add_library(tacksim_base STATIC error.cpp files.cpp temps.cpp csv.cpp format.cpp progress.cpp parallel.cpp quantile.cpp suggest.cpp)
target_include_directories(tacksim_base PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(tacksim_base PRIVATE Threads::Threads)
