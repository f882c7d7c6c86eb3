# A tiny project that uses rockdem the way a user would (app: rockdem::rockdem, app_io:
# rockdem::io), driven by run.cmake (ctest consumer.*).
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
  find_package(rockdem 0.1 REQUIRED COMPONENTS io)
  message(STATUS "found rockdem ${rockdem_VERSION} in ${rockdem_DIR}")
endif()

# rockdem::rockdem and rockdem::io may carry an include path, C++20 and libraries, but no compiler
# or linker flags; rockdem::rockdem, the engine and the laws, does without nlohmann_json.
foreach(target IN ITEMS rockdem::rockdem rockdem::io)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "rockdem provides no ${target}")
  endif()
  foreach(property IN ITEMS INTERFACE_COMPILE_OPTIONS INTERFACE_LINK_OPTIONS)
    get_target_property(value ${target} ${property})
    if(value)
      message(FATAL_ERROR "${target} sets ${property} on its users: ${value}")
    endif()
  endforeach()
endforeach()
get_target_property(core_libraries rockdem::rockdem INTERFACE_LINK_LIBRARIES)
if(core_libraries MATCHES "nlohmann")
  message(FATAL_ERROR "rockdem::rockdem links nlohmann_json: ${core_libraries}")
endif()

# app: the umbrella header (rockdem::rockdem); app_io: a file format reader (rockdem::io).
add_executable(app main.cpp)
target_link_libraries(app PRIVATE rockdem::rockdem)
add_executable(app_io main_io.cpp)
target_link_libraries(app_io PRIVATE rockdem::io)
