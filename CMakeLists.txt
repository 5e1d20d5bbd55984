cmake_minimum_required(VERSION 3.22)
# The one version string: `edgebench --version`, index.json, eval summaries, Python's
# edgebench.__version__; pyproject.toml repeats it (test Version.IsOneStringEverywhere).
project(edgebench VERSION 0.2.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(EDGEBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EDGEBENCH_TESTS "Build the tests" ON)
option(EDGEBENCH_BENCH "Build the benchmarks" ON)
option(EDGEBENCH_PYTHON "Build the Python module (needs python3-dev, pybind11-dev)" ON)
option(EDGEBENCH_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
option(EDGEBENCH_WERROR "Treat compiler warnings as errors (CI: EDGEBENCH_WERROR=1 scripts/build.sh)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# The default (release) build is the one kept warning-free; the sanitized build's instrumented
# optimizer reports false positives inside third-party headers (-Wmaybe-uninitialized in
# OpenMesh's property containers), so it is not held to -Werror.
if(EDGEBENCH_WERROR AND NOT EDGEBENCH_SANITIZE)
  add_compile_options(-Werror)
  add_link_options(-Werror)  # the Python module's link-time (LTO) warnings too
endif()
if(EDGEBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EDGEBENCH_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EDGEBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(core)
add_subdirectory(load)
add_subdirectory(batch)
add_subdirectory(tokenizer)
add_subdirectory(metrics)
add_subdirectory(prep)
add_subdirectory(render)
add_subdirectory(eval)
add_subdirectory(reports)
add_subdirectory(cli)
# A sanitized extension cannot load into an unsanitized interpreter; sanitizer builds skip it.
if(EDGEBENCH_PYTHON AND NOT EDGEBENCH_SANITIZE)
  add_subdirectory(python)
endif()

# Generated meshes shared by the tests and the benchmarks.
add_library(edgebench_testing STATIC tests/support/test_meshes.cpp)
target_include_directories(edgebench_testing PUBLIC tests/support)
target_link_libraries(edgebench_testing PUBLIC edgebench_tokenizer edgebench_core)

if(EDGEBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(EDGEBENCH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EDGEBENCH_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
