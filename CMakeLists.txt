cmake_minimum_required(VERSION 3.25)
project(tacksim VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the physics step is the product, and Debug is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TACKSIM_WERROR "Treat warnings as errors" OFF)
option(TACKSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TACKSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TACKSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TACKSIM_FUZZ "Build the libFuzzer harnesses (clang; ASan and UBSan) and only what they need" OFF)
option(TACKSIM_BUILD_PYTHON "Build the Python module (import tacksim; pybind11, numpy)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# the static libraries go into the Python module too (a shared object): position-independent
# code everywhere, which costs the physics step nothing measurable (BENCHMARKS.md, session 10).
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# determinism: no fused multiply-add contraction, never -ffast-math (STYLE.md).
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(TACKSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(TACKSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TACKSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TACKSIM_FUZZ needs clang (CXX=clang++-14; Debian's clang-14 and libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(TACKSIM_BUILD_TESTS OFF)
  set(TACKSIM_BUILD_BENCHMARKS OFF)
endif()
# the Python module under the sanitizers runs with them preloaded into the interpreter
# (tests/CMakeLists.txt, TACKSIM_PYTHON_PRELOAD); the fuzz build has no module.
if(TACKSIM_FUZZ)
  set(TACKSIM_BUILD_PYTHON OFF)
endif()
# link-time optimisation of the Release build: the physics step calls across models/ and sim/, and
# inlining there takes 5% off a closed-loop episode (BENCHMARKS.md); the results are the same to the
# bit, since no multiply-add is contracted either way. It costs the build half a minute.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT TACKSIM_SANITIZE AND NOT TACKSIM_FUZZ AND
   NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT tacksim_ipo)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${tacksim_ipo})
endif()

find_package(PkgConfig REQUIRED)
# double-precision Bullet; Debian's BulletConfig.cmake is broken, so pkg-config it is.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)
find_package(NLopt REQUIRED)  # sim2real/fit: derivative-free optimisation
# tacksim serve (live/): ZeroMQ's C library; cppzmq's header-only C++ binding (zmq.hpp) beside it.
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
find_path(CPPZMQ_INCLUDE_DIR zmq.hpp REQUIRED)
# rendering: software OpenGL without a display (OSMesa), PNG and video (OpenCV's FFmpeg backend).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Debian's modular OpenCV packages (libopencv-{core,imgproc,imgcodecs,videoio}-dev) ship no
# OpenCVConfig.cmake (that comes with the meta package and all of OpenCV, VTK included), so the
# four libraries are found one by one.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs videoio)
  find_library(OPENCV_${m}_LIBRARY opencv_${m} REQUIRED)
  add_library(opencv_${m} UNKNOWN IMPORTED)
  set_target_properties(opencv_${m} PROPERTIES IMPORTED_LOCATION ${OPENCV_${m}_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
endforeach()
# batches under mpirun (Open MPI from Debian); on when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(TACKSIM_WITH_MPI "Build tacksim batch with MPI (mpirun -n R tacksim batch ...)" ${MPI_CXX_FOUND})
if(TACKSIM_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "TACKSIM_WITH_MPI is on but no MPI was found (Debian: libopenmpi-dev)")
endif()

configure_file(cli/version.h.in ${CMAKE_BINARY_DIR}/generated/tacksim_version.h @ONLY)

# one folder, one library; dependencies flow one way (DESIGN.md §1, docs/design-notes.md).
add_subdirectory(base)
add_subdirectory(models)
add_subdirectory(policy)
add_subdirectory(sim)
add_subdirectory(batch)
add_subdirectory(sim2real)
add_subdirectory(render)
add_subdirectory(live)
add_subdirectory(cli)  # the command-line fuzzer parses with it
add_subdirectory(fuzz)
if(NOT TACKSIM_FUZZ)
  add_subdirectory(examples)
endif()
if(NOT TACKSIM_FUZZ)  # the harnesses need no Python
  if(TACKSIM_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()

if(TACKSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TACKSIM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
