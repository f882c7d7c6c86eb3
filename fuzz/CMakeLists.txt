# libFuzzer targets for rockdem's input readers: a standalone project (clang only), so that the
# library's own build never needs clang or the fuzzer runtime. scripts/fuzz.sh builds and runs it:
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz
#   build-fuzz/config_reader fuzz/corpus/config_reader -max_total_time=60
#
#   config_reader       flat-JSON config files and command lines (io/options.hpp)
#   checkpoint_reader   state and run checkpoints (io/checkpoint.hpp)
#   sweep_reader        sweep files (ensemble/sweep_plan.hpp)
#   make_seeds          writes valid checkpoints (the checkpoint seeds of fuzz/corpus/)
#
# With -DROCKDEM_FUZZ_COVERAGE=ON the targets are built for llvm-cov instead (scripts/fuzz.sh
# --coverage): running one over a corpus with -runs=0 gives the lines of the readers it reaches.
cmake_minimum_required(VERSION 3.21)
project(rockdem_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_EXTENSIONS OFF)

# The library as a subproject: not top level, so none of its tests, examples or benchmarks.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. rockdem EXCLUDE_FROM_ALL)

option(ROCKDEM_FUZZ_COVERAGE "Build the targets for source coverage (llvm-cov), not to fuzz" OFF)
if(ROCKDEM_FUZZ_COVERAGE)
  set(ROCKDEM_FUZZ_FLAGS -fsanitize=fuzzer -fprofile-instr-generate -fcoverage-mapping)
else()
  set(ROCKDEM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
endif()
foreach(target IN ITEMS config_reader checkpoint_reader sweep_reader)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rockdem::io)
  target_compile_options(${target} PRIVATE ${ROCKDEM_FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(${target} PRIVATE ${ROCKDEM_FUZZ_FLAGS})
endforeach()

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE rockdem::io)
target_compile_options(make_seeds PRIVATE -fsanitize=address,undefined -Wall -Wextra)
target_link_options(make_seeds PRIVATE -fsanitize=address,undefined)
