# rockdem: header-only C++20 bonded-particle DEM of rock.
#
# The library is two INTERFACE targets: rockdem::rockdem, the engine and the laws, whose only
# usage requirements are the include path, C++20, Eigen and the threads library; and rockdem::io,
# the file formats (io/*.hpp: JSON summaries and config files, checkpoints, CSV, VTK, SVG) and
# the laboratory programs' headers that write or read them, which adds nlohmann_json. Tests,
# examples and benchmarks are built only when rockdem is the top-level project; their warning and
# sanitizer flags live on helper targets that only they link, so nothing here changes a user's
# global flags.
cmake_minimum_required(VERSION 3.21) # PROJECT_IS_TOP_LEVEL
project(rockdem VERSION 0.1.0 LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_EXTENSIONS OFF) # -std=c++20 for our own targets, not gnu++20
endif()

option(ROCKDEM_BUILD_TESTS "Build the rockdem tests" ${PROJECT_IS_TOP_LEVEL})
option(ROCKDEM_BUILD_EXAMPLES "Build the rockdem examples" ${PROJECT_IS_TOP_LEVEL})
option(ROCKDEM_BUILD_BENCHMARKS "Build the rockdem benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ROCKDEM_MPI "Build sweep and calibrate with MPI when an MPI library is found" ON)
option(ROCKDEM_SANITIZE "Build rockdem's tests and examples with ASan and UBSan" OFF)
# Off by default so that every build gives the published numbers bit for bit: with it, GCC
# contracts a*b + c into fused multiply-adds, which changes the last bits of every result (and
# so, the failure of a bonded specimen being chaotic, its crack path); the step is about 1.25x
# faster on the paper's specimen (docs/performance.md).
option(ROCKDEM_NATIVE "Compile rockdem's own tests, examples and benchmarks with -march=native" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED) # the step's worker threads (settings::threads)
# nlohmann_json 3.9 or later (ordered_json) for rockdem::io: required by our own tests, examples
# and benchmarks, optional for a project that adds rockdem as a subdirectory (no rockdem::io
# without it).
if(ROCKDEM_BUILD_TESTS OR ROCKDEM_BUILD_EXAMPLES OR ROCKDEM_BUILD_BENCHMARKS)
  find_package(nlohmann_json 3.9 REQUIRED)
else()
  find_package(nlohmann_json 3.9 QUIET)
endif()

# --- the library ----------------------------------------------------------------------------------
add_library(rockdem INTERFACE)
add_library(rockdem::rockdem ALIAS rockdem)
target_include_directories(rockdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rockdem INTERFACE cxx_std_20)
target_link_libraries(rockdem INTERFACE Eigen3::Eigen Threads::Threads)

if(nlohmann_json_FOUND)
  add_library(rockdem_io INTERFACE)
  add_library(rockdem::io ALIAS rockdem_io)
  set_target_properties(rockdem_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(rockdem_io INTERFACE rockdem nlohmann_json::nlohmann_json)
endif()

# MPI (Open MPI: libopenmpi-dev openmpi-bin), optional: with it the ensemble programs (sweep,
# calibrate) spread their runs over MPI ranks (include/rockdem/ensemble/mpi_work_queue.hpp);
# without it they run them on local processes and threads. Nothing else depends on it.
set(ROCKDEM_HAVE_MPI OFF)
if(ROCKDEM_MPI AND (ROCKDEM_BUILD_TESTS OR ROCKDEM_BUILD_EXAMPLES OR ROCKDEM_BUILD_BENCHMARKS))
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(ROCKDEM_HAVE_MPI ON)
    add_library(rockdem_mpi INTERFACE) # our programs' and tests' link to MPI
    target_link_libraries(rockdem_mpi INTERFACE rockdem MPI::MPI_CXX)
    target_compile_definitions(rockdem_mpi INTERFACE ROCKDEM_HAVE_MPI=1)
  endif()
  message(STATUS "rockdem: MPI ${MPI_CXX_FOUND} (ensembles over MPI ranks: ${ROCKDEM_HAVE_MPI})")
endif()

# --- install and package config -------------------------------------------------------------------
set(ROCKDEM_INSTALL_CMAKEDIR "lib/cmake/rockdem")
install(TARGETS rockdem EXPORT rockdemTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rockdemTargets NAMESPACE rockdem:: DESTINATION ${ROCKDEM_INSTALL_CMAKEDIR})
if(TARGET rockdem_io) # its own export set: rockdem::rockdem loads without nlohmann_json
  install(TARGETS rockdem_io EXPORT rockdemIoTargets)
  install(EXPORT rockdemIoTargets NAMESPACE rockdem:: DESTINATION ${ROCKDEM_INSTALL_CMAKEDIR})
endif()
configure_package_config_file(cmake/rockdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
  INSTALL_DESTINATION ${ROCKDEM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT) # header-only: the package fits any architecture
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
  DESTINATION ${ROCKDEM_INSTALL_CMAKEDIR})

# --- our own targets: tests, examples, benchmarks -------------------------------------------------
if(ROCKDEM_BUILD_TESTS OR ROCKDEM_BUILD_EXAMPLES OR ROCKDEM_BUILD_BENCHMARKS)
  # Warnings (and ROCKDEM_NATIVE's -march=native) for rockdem's own executables only (never
  # exported, never on users).
  add_library(rockdem_warnings INTERFACE)
  target_compile_options(rockdem_warnings INTERFACE
    $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic>
    $<$<CXX_COMPILER_ID:MSVC>:/W4>)
  if(ROCKDEM_NATIVE)
    target_compile_options(rockdem_warnings INTERFACE
      $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-march=native>)
  endif()

  # ASan + UBSan for tests and examples when ROCKDEM_SANITIZE is on; empty otherwise.
  add_library(rockdem_sanitizers INTERFACE)
  if(ROCKDEM_SANITIZE)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      message(FATAL_ERROR "ROCKDEM_SANITIZE needs GCC or Clang (got ${CMAKE_CXX_COMPILER_ID})")
    endif()
    set(_rockdem_san -fsanitize=address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer)
    target_compile_options(rockdem_sanitizers INTERFACE ${_rockdem_san})
    target_link_options(rockdem_sanitizers INTERFACE ${_rockdem_san})
  endif()
endif()

if(ROCKDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ROCKDEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
