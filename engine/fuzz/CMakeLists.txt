# libFuzzer harnesses of the engine's input readers (docs/fuzzing.md). A separate project, so the
# default engine build is untouched; it compiles only the reader sources it needs:
#   cmake -S engine/fuzz -B build/fuzz-c -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz-c
# (scripts/fuzz does this). Needs clang with the libFuzzer runtime (Debian: clang, libclang-rt-XX-dev).
cmake_minimum_required(VERSION 3.18)
project(wcf_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "wcf_fuzz needs clang++ (libFuzzer): pass -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")

set(WCF_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers besides fuzzer")
set(ENGINE_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../src)
set(FUZZ_FLAGS -fsanitize=fuzzer,${WCF_FUZZ_SANITIZERS} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)

# The readers, instrumented for coverage (fuzzer-no-link: the entry point comes per harness).
add_library(wcf_fuzz_readers STATIC
  ${ENGINE_SRC}/core/run_config.cpp
  ${ENGINE_SRC}/io/inlet_series.cpp
  ${ENGINE_SRC}/io/snapshot.cpp)
# the snapshot writer's helper (compiled in when present in the engine sources)
if(EXISTS ${ENGINE_SRC}/io/atomic_file.cpp)
  target_sources(wcf_fuzz_readers PRIVATE ${ENGINE_SRC}/io/atomic_file.cpp)
endif()
target_include_directories(wcf_fuzz_readers PUBLIC ${ENGINE_SRC})
target_compile_options(wcf_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link,${WCF_FUZZ_SANITIZERS}
                       -fno-sanitize-recover=all -fno-omit-frame-pointer -Wall -Wextra)

foreach(t run_config inlet_series current_profile snapshot)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_compile_options(fuzz_${t} PRIVATE ${FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(fuzz_${t} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(fuzz_${t} PRIVATE wcf_fuzz_readers)
endforeach()
