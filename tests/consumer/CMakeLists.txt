# A tiny project that uses rockdem the way a user would, driven by run.cmake (ctest consumer.*).
#   default:                          find_package(rockdem) from an installed prefix
#   -DROCKDEM_SOURCE_DIR=<rockdem>:   add_subdirectory(<rockdem>), which must not build our tests
cmake_minimum_required(VERSION 3.21)
project(rockdem_consumer LANGUAGES CXX)

if(DEFINED ROCKDEM_SOURCE_DIR)
  set(build_type_before "$CACHE{CMAKE_BUILD_TYPE}")
  set(cxx_flags_before "$CACHE{CMAKE_CXX_FLAGS}")
  add_subdirectory(${ROCKDEM_SOURCE_DIR} rockdem_build)
  foreach(target IN ITEMS rockdem_test_main rockdem_warnings rockdem_sanitizers)
    if(TARGET ${target})
      message(FATAL_ERROR "add_subdirectory(rockdem) created ${target}: tests, examples or "
                          "benchmarks are on although rockdem is not the top-level project")
    endif()
  endforeach()
  if(NOT "$CACHE{CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}"
     OR NOT "$CACHE{CMAKE_CXX_FLAGS}" STREQUAL "${cxx_flags_before}")
    message(FATAL_ERROR "add_subdirectory(rockdem) changed the cached CMAKE_BUILD_TYPE or "
                        "CMAKE_CXX_FLAGS")
  endif()
else()
  find_package(rockdem 0.1 REQUIRED)
  message(STATUS "found rockdem ${rockdem_VERSION} in ${rockdem_DIR}")
endif()

# rockdem::rockdem may carry an include path, C++20 and libraries, but no compiler or linker flags.
foreach(property IN ITEMS INTERFACE_COMPILE_OPTIONS INTERFACE_LINK_OPTIONS)
  get_target_property(value rockdem::rockdem ${property})
  if(value)
    message(FATAL_ERROR "rockdem::rockdem sets ${property} on its users: ${value}")
  endif()
endforeach()

add_executable(app main.cpp)
target_link_libraries(app PRIVATE rockdem::rockdem)
