cmake_minimum_required(VERSION 3.18)
project(wcf_engine LANGUAGES CXX)

# Release by default; -O3 only (no -march=native: the CI machine may differ).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

set(WCF_ENABLE_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO (if nvcc is found), ON, OFF")
set_property(CACHE WCF_ENABLE_CUDA PROPERTY STRINGS AUTO ON OFF)

find_package(OpenMP REQUIRED)

add_library(wcf_core STATIC
  src/core/run_config.cpp
  src/core/solver.cpp
  src/neighbour/cell_list.cpp
  src/io/snapshot.cpp
  src/io/run_log.cpp
  src/io/atomic_file.cpp
  src/io/checkpoint.cpp
  src/io/inlet_series.cpp
  src/io/probes.cpp
  src/backend/cpu/solver_cpu.cpp
  src/app/simulation.cpp)
target_include_directories(wcf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wcf_core PUBLIC OpenMP::OpenMP_CXX)
target_compile_options(wcf_core PRIVATE -Wall -Wextra)

# Features compiled out, for the benchmark of scripts/bench-features (src/core/features.h).
set(WCF_COMPILE_OUT "" CACHE STRING "Features to compile out: open_boundaries;damping (benchmarks)")
foreach(f IN LISTS WCF_COMPILE_OUT)
  if(f STREQUAL "open_boundaries")
    target_compile_definitions(wcf_core PUBLIC WCF_NO_OPEN_BOUNDARIES=1)
  elseif(f STREQUAL "damping")
    target_compile_definitions(wcf_core PUBLIC WCF_NO_DAMPING=1)
  else()
    message(FATAL_ERROR "WCF_COMPILE_OUT: unknown feature '${f}' (expected open_boundaries, damping)")
  endif()
endforeach()

# ---- CUDA backend: sm_90 (the full time loop on one GPU, docs/performance.md)
set(WCF_HAVE_CUDA OFF)
if(NOT WCF_ENABLE_CUDA STREQUAL "OFF")
  if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(WCF_HAVE_CUDA ON)
  elseif(WCF_ENABLE_CUDA STREQUAL "ON")
    message(FATAL_ERROR "WCF_ENABLE_CUDA=ON but no CUDA compiler was found")
  endif()
endif()
if(WCF_HAVE_CUDA)
  set(CMAKE_CUDA_ARCHITECTURES 90)
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  set(CMAKE_CUDA_FLAGS_RELEASE "-O3 -DNDEBUG")
  find_package(CUDAToolkit REQUIRED)
  add_library(wcf_cuda STATIC src/backend/cuda/solver_cuda.cu)
  set_target_properties(wcf_cuda PROPERTIES CUDA_ARCHITECTURES 90)
  target_compile_options(wcf_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xptxas=-warn-spills>)
  target_link_libraries(wcf_cuda PUBLIC wcf_core CUDA::cudart)
  target_compile_definitions(wcf_cuda PUBLIC WCF_HAVE_CUDA=1)
  # The driver (src/app/simulation.cpp, in wcf_core) builds the CUDA solver for --backend
  # cuda: wcf_core and wcf_cuda depend on each other (a cycle CMake allows for static libs).
  target_compile_definitions(wcf_core PUBLIC WCF_HAVE_CUDA=1)
  target_link_libraries(wcf_core PUBLIC wcf_cuda)
  # GPU benchmark (scripts/bench-gpu)
  add_executable(wcf-bench-gpu src/backend/cuda/bench_gpu.cpp)
  target_link_libraries(wcf-bench-gpu PRIVATE wcf_cuda wcf_core)
  message(STATUS "wcf-engine: CUDA backend enabled, sm_90, ${CMAKE_CUDA_COMPILER}")
else()
  message(STATUS "wcf-engine: CUDA backend disabled")
endif()

add_executable(wcf-engine src/app/main.cpp)
target_link_libraries(wcf-engine PRIVATE wcf_core)
if(WCF_HAVE_CUDA)
  target_link_libraries(wcf-engine PRIVATE wcf_cuda)
endif()

# ---- tests
enable_testing()
find_package(GTest REQUIRED)
set(WCF_TEST_SOURCES
  tests/test_kernel.cpp
  tests/test_cell_list.cpp
  tests/test_cell_reach.cpp
  tests/test_eos.cpp
  tests/test_timestep.cpp
  tests/test_mdbc.cpp
  tests/test_wall_guard.cpp
  tests/test_density_diffusion.cpp
  tests/test_interaction.cpp
  tests/test_hydrostatic_reference.cpp
  tests/test_snapshot.cpp
  tests/test_run_config.cpp
  tests/test_still_water.cpp
  tests/test_run_case.cpp
  tests/test_guards.cpp
  tests/test_inlet_series.cpp
  tests/test_damping.cpp
  tests/test_open_boundary.cpp
  tests/test_open_boundary_run.cpp
  tests/test_obc_lattice.cpp
  tests/test_restart.cpp
  tests/test_probe.cpp)
if(WCF_HAVE_CUDA)
  list(APPEND WCF_TEST_SOURCES tests/test_cuda.cpp tests/test_cuda_loop.cpp tests/test_cuda_obc.cpp
    tests/test_cuda_restart.cpp tests/test_cuda_probes.cpp)
endif()
# replay of the fuzzing corpus and regressions (engine/fuzz, docs/fuzzing.md)
list(APPEND WCF_TEST_SOURCES tests/test_fuzz_regressions.cpp)
add_executable(wcf_engine_tests ${WCF_TEST_SOURCES})
target_compile_definitions(wcf_engine_tests PRIVATE WCF_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
target_link_libraries(wcf_engine_tests PRIVATE wcf_core GTest::gtest GTest::gtest_main)
if(WCF_HAVE_CUDA)
  target_link_libraries(wcf_engine_tests PRIVATE wcf_cuda)
endif()
target_compile_definitions(wcf_engine_tests PRIVATE
  WCF_ENGINE_EXE="$<TARGET_FILE:wcf-engine>")
include(GoogleTest)
gtest_discover_tests(wcf_engine_tests DISCOVERY_TIMEOUT 60)
