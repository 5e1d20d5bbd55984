# The Python module: build/python/edgebench (PYTHONPATH=build/python), or `pip install .`.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
# Link-time optimization through CMake (-flto=auto: parallel, without lto-wrapper's "serial
# compilation" warning) rather than pybind11's plain -flto; pybind11 leaves it to CMake when set.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
pybind11_add_module(edgebench_python MODULE module.cpp)
set_target_properties(edgebench_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/edgebench)
target_link_libraries(edgebench_python PRIVATE edgebench_metrics edgebench_tokenizer edgebench_load ${CMAKE_DL_LIBS})
# The rest of the package, copied whenever it changes (not only when the module relinks): the
# Python part, and the loader helper that load_mesh runs assimp in (found beside _core*.so).
set(PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/edgebench)
add_custom_command(OUTPUT ${PACKAGE_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/edgebench/__init__.py ${PACKAGE_DIR}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/edgebench/__init__.py)
add_custom_command(OUTPUT ${PACKAGE_DIR}/edgebench-load-worker
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:edgebench-load-worker> ${PACKAGE_DIR}/edgebench-load-worker
  DEPENDS edgebench-load-worker $<TARGET_FILE:edgebench-load-worker>)
add_custom_target(edgebench_python_package ALL DEPENDS ${PACKAGE_DIR}/__init__.py ${PACKAGE_DIR}/edgebench-load-worker)
add_dependencies(edgebench_python edgebench_python_package)
