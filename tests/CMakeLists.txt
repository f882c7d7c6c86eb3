# rockdem tests: one doctest executable per tests/<family>/<name>.cpp, registered as the ctest
# <family>.<name>. New test files are picked up at the next build (CONFIGURE_DEPENDS).
#
#   tests/main.cpp        doctest's main, compiled once (object library rockdem_test_main)
#   tests/static/         compile-time tests; all_headers*.cpp form one executable (see below)
#   tests/consumer/       a separate project that uses rockdem from outside (not globbed)
find_package(doctest REQUIRED)
find_package(Boost 1.70 REQUIRED) # headers only, for the Odeint adapter and its tests

set(ROCKDEM_TEST_TIMEOUT 300 CACHE STRING "Per-test ctest timeout in seconds")

add_library(rockdem_test_main OBJECT main.cpp)
target_link_libraries(rockdem_test_main
  PUBLIC doctest::doctest rockdem::rockdem Boost::headers rockdem_sanitizers
  PRIVATE rockdem_warnings)

# rockdem_add_test(<name> <source>...): one executable <name> from the sources and doctest's
# main, registered with ctest under the same name.
function(rockdem_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rockdem_test_main rockdem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Tests are physics runs: optimise them even in a Debug build.
  target_compile_options(${name} PRIVATE
    $<$<AND:$<CXX_COMPILER_ID:GNU,Clang,AppleClang>,$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>>:-O2>)
  add_test(NAME ${name} COMMAND ${name})
  string(REGEX REPLACE "\\..*$" "" family "${name}")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ROCKDEM_TEST_TIMEOUT} LABELS ${family})
  if(ROCKDEM_SANITIZE)
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1")
  endif()
endfunction()

# --- one test per source ---------------------------------------------------------------------------
file(GLOB_RECURSE ROCKDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
foreach(source IN LISTS ROCKDEM_TEST_SOURCES)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${source})
  if(rel MATCHES "^consumer/" OR rel MATCHES "^static/all_headers.*\\.cpp$")
    continue()
  endif()
  string(REGEX REPLACE "\\.cpp$" "" name "${rel}")
  string(REPLACE "/" "." name "${name}")
  rockdem_add_test(${name} ${source})
endforeach()

# --- static.all_headers ---------------------------------------------------------------------------
# The umbrella header in two translation units (ODR: a non-inline definition in a header fails to
# link), plus one generated translation unit per public header that includes only that header
# (self-containment: a header that relies on an earlier include fails to compile).
file(GLOB_RECURSE ROCKDEM_HEADERS CONFIGURE_DEPENDS
  RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/rockdem/*.hpp)
set(self_contained_sources)
foreach(header IN LISTS ROCKDEM_HEADERS)
  string(REGEX REPLACE "\\.hpp$" ".cpp" generated "${CMAKE_CURRENT_BINARY_DIR}/self_contained/${header}")
  file(CONFIGURE OUTPUT ${generated} CONTENT "#include <${header}>\n")
  list(APPEND self_contained_sources ${generated})
endforeach()
rockdem_add_test(static.all_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/static/all_headers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static/all_headers_2.cpp
  ${self_contained_sources})

# --- consumers: rockdem used from another CMake project -------------------------------------------
# consumer.find_package: install this build tree into a prefix, then find_package(rockdem) there.
# consumer.add_subdirectory: add_subdirectory(<rockdem source>) must not build our tests.
foreach(mode IN ITEMS find_package add_subdirectory)
  add_test(NAME consumer.${mode}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DROCKDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DROCKDEM_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer/${mode}
      -DCONFIG=$<CONFIG>
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DEigen3_DIR=${Eigen3_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(consumer.${mode} PROPERTIES TIMEOUT ${ROCKDEM_TEST_TIMEOUT} LABELS consumer)
endforeach()
