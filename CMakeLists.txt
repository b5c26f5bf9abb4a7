cmake_minimum_required(VERSION 3.22)
project(pinnpc VERSION 0.1.0 LANGUAGES CXX C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # base_dir = the checkout: paths inside it reach ccache relative to the build folder, so a
  # second checkout (a CI clone, a worktree) hits the cache of the first.
  set(PINNPC_CCACHE env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PINNPC_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${PINNPC_CCACHE})
endif()

# Where ../shared (QP test problems, the paper) lives; tests that need it skip without it.
set(PINNPC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Path to the shared/ folder")
option(PINNPC_BUILD_TRAINER "Build the libtorch trainer" ON)
option(PINNPC_BUILD_TESTS "Build the tests" ON)
option(PINNPC_BUILD_BENCH "Build the Google benchmarks" ON)
option(PINNPC_BUILD_PYTHON "Build the pinnpc Python package (pybind11; docs/python.md)" ON)
# The real-time kernels (MPC, PINN inference) vectorize with the host's AVX2/FMA when built
# for it; turn off for a binary that must run on other x86-64 machines.
option(PINNPC_NATIVE "Optimize for the building machine (-march=native)" ON)

# Unity builds: each target's sources compile as one translation unit, so that its headers
# (Eigen, yaml-cpp, nlohmann/json, gtest, torch) are parsed and their templates instantiated
# once per target instead of once per file — the cold build's CPU time is about halved
# (docs/testing.md "How long make test takes"); the binaries compute the same bits. Turn off
# (-DPINNPC_UNITY_BUILD=OFF) when editing one file of a large target again and again.
option(PINNPC_UNITY_BUILD "Compile each target as one translation unit" ON)
if(PINNPC_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(PINNPC_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
# Headless (EGL) OpenGL for the offscreen video of `pinnpc sim --video` (src/sim/video_recorder.cpp).
find_package(OpenGL REQUIRED COMPONENTS EGL)

# MuJoCo 2.2.2's exported target lists a missing include dir: link the library directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(mujoco_lib INTERFACE)
target_link_libraries(mujoco_lib INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(mujoco_lib SYSTEM INTERFACE /usr/include)

add_subdirectory(src)
add_subdirectory(apps)
if(PINNPC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PINNPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(PINNPC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
