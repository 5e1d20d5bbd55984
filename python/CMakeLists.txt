# The Python module: build/python/edgebench (PYTHONPATH=build/python), or `pip install .`.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(edgebench_python MODULE module.cpp)
set_target_properties(edgebench_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/edgebench)
target_link_libraries(edgebench_python PRIVATE edgebench_metrics edgebench_tokenizer edgebench_core)
add_custom_command(TARGET edgebench_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/edgebench/__init__.py
          ${CMAKE_BINARY_DIR}/python/edgebench/__init__.py)
