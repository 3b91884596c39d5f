# import tacksim (DESIGN.md §1, docs/python.md): the environments' C++ side (env.cpp, no Python)
# and its pybind11 binding, linked with the same static libraries as the tacksim command, built
# into build/python/tacksim/ beside the package's Python files (PYTHONPATH=build/python).
if(NOT CMAKE_POSITION_INDEPENDENT_CODE)
  message(FATAL_ERROR "the Python module links the static libraries into a shared object: "
                      "CMAKE_POSITION_INDEPENDENT_CODE must be ON (or TACKSIM_BUILD_PYTHON OFF)")
endif()
# Debian's interpreter, whose numpy and pytest the README installs (-DPython3_EXECUTABLE=… for another).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # VecEnv's threads (GCC's libgomp keeps them between steps)
pybind11_add_module(tacksim_python MODULE env.cpp objects.cpp module.cpp)
set_target_properties(tacksim_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/tacksim)
target_include_directories(tacksim_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tacksim_python PRIVATE TACKSIM_PYTHON_VERSION="${PROJECT_VERSION}")
target_link_libraries(tacksim_python PRIVATE tacksim_batch tacksim_sim tacksim_policy tacksim_models tacksim_base
                      tacksim_render_loader OpenMP::OpenMP_CXX)
# where the registered Gymnasium environments find their scenes: this source tree.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/python/tacksim/_paths.py
     CONTENT "# written by python/CMakeLists.txt\nSCENES = \"${PROJECT_SOURCE_DIR}/scenes\"\n")
foreach(f __init__.py spaces.py remote.py)
  configure_file(tacksim/${f} ${CMAKE_BINARY_DIR}/python/tacksim/${f} COPYONLY)
endforeach()
# cmake --install: the package as pip installs it (a folder of site-packages, or
# TACKSIM_PYTHON_INSTALL_DIR): the module, the render module beside it, the Python files and the
# scenes as package data, so that it finds everything relative to itself (docs/python.md).
set(TACKSIM_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "where cmake --install puts the tacksim package, under the prefix")
install(TARGETS tacksim_python LIBRARY DESTINATION ${TACKSIM_PYTHON_INSTALL_DIR}/tacksim)
install(TARGETS tacksim_render LIBRARY DESTINATION ${TACKSIM_PYTHON_INSTALL_DIR}/tacksim)
install(FILES tacksim/__init__.py tacksim/spaces.py tacksim/remote.py DESTINATION ${TACKSIM_PYTHON_INSTALL_DIR}/tacksim)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${TACKSIM_PYTHON_INSTALL_DIR}/tacksim/scenes)
# the interpreter the tests run the module with (tests/CMakeLists.txt).
set(TACKSIM_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "the Python of the module")
