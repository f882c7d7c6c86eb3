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
  PUBLIC doctest::doctest rockdem::io Boost::headers rockdem_sanitizers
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
# The MPI work queue needs <mpi.h>: compiled with MPI where it is found, left out otherwise.
if(NOT ROCKDEM_HAVE_MPI)
  list(REMOVE_ITEM ROCKDEM_HEADERS rockdem/ensemble/mpi_work_queue.hpp)
endif()
foreach(header IN LISTS ROCKDEM_HEADERS)
  string(REGEX REPLACE "\\.hpp$" ".cpp" generated "${CMAKE_CURRENT_BINARY_DIR}/self_contained/${header}")
  file(CONFIGURE OUTPUT ${generated} CONTENT "#include <${header}>\n")
  list(APPEND self_contained_sources ${generated})
endforeach()
rockdem_add_test(static.all_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/static/all_headers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static/all_headers_2.cpp
  ${self_contained_sources})
if(ROCKDEM_HAVE_MPI)
  target_link_libraries(static.all_headers PRIVATE rockdem_mpi)
endif()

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
      -Dnlohmann_json_DIR=${nlohmann_json_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(consumer.${mode} PROPERTIES TIMEOUT ${ROCKDEM_TEST_TIMEOUT} LABELS consumer)
endforeach()

# --- the example programs' script tests ----------------------------------------------------------
# rockdem_example_script(NAME SCRIPT ARGS...): tests/examples/SCRIPT run by bash as ctest
# examples.NAME, labelled examples; exit 77 (a program not built yet) reports it skipped.
if(ROCKDEM_BUILD_EXAMPLES)
  find_program(ROCKDEM_BASH bash REQUIRED)
  function(rockdem_example_script name script)
    add_test(NAME examples.${name}
      COMMAND ${ROCKDEM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/examples/${script} ${ARGN})
    set_tests_properties(examples.${name} PROPERTIES
      TIMEOUT ${ROCKDEM_TEST_TIMEOUT} LABELS examples SKIP_RETURN_CODE 77)
    if(ROCKDEM_SANITIZE)
      set_property(TEST examples.${name} APPEND PROPERTY ENVIRONMENT
        "UBSAN_OPTIONS=print_stacktrace=1")
    endif()
  endfunction()

  # examples.bad_input: every program of examples/ (the same glob as examples/CMakeLists.txt)
  # refuses bad flags, config files, output directories and checkpoints on one line.
  file(GLOB ROCKDEM_EXAMPLE_PROGRAMS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.cpp)
  set(example_programs)
  foreach(source IN LISTS ROCKDEM_EXAMPLE_PROGRAMS)
    get_filename_component(name ${source} NAME_WE)
    list(APPEND example_programs $<TARGET_FILE:${name}>)
  endforeach()
  rockdem_example_script(bad_input bad_input.sh ${example_programs})

  # examples.paper_ucs_resume: paper_ucs killed with SIGKILL after a checkpoint and resumed with
  # --resume writes curve.csv and cracks.csv byte for byte as an uninterrupted run (radial and
  # axial control); damaged checkpoints are refused with one line, nothing written.
  rockdem_example_script(paper_ucs_resume paper_ucs_resume.sh
    $<TARGET_FILE:paper_ucs> ${CMAKE_CURRENT_BINARY_DIR}/examples/paper_ucs_resume)

  # examples.minimal: examples/minimal at its defaults (500 disks, a few seconds) prints a
  # positive UCS, E, nu and the class, and these are paper_ucs's on the same specimen.
  rockdem_example_script(minimal minimal.sh
    $<TARGET_FILE:minimal> $<TARGET_FILE:paper_ucs> ${CMAKE_CURRENT_BINARY_DIR}/examples/minimal)

  # examples.sweep: the sweep program's modes (--jobs 1 and 2, --index, mpirun -np 2 where built
  # with MPI) give the same outputs byte for byte; a failed run, a killed and restarted sweep,
  # bad sweep files.
  if(ROCKDEM_HAVE_MPI) # the launcher of the two tests below; "none": they skip the MPI part
    set(sweep_launcher ${MPIEXEC_EXECUTABLE})
  else()
    set(sweep_launcher none)
  endif()
  rockdem_example_script(sweep sweep.sh
    $<TARGET_FILE:sweep> ${CMAKE_CURRENT_BINARY_DIR}/examples/sweep ${sweep_launcher})

  # examples.calibrate_ranks: calibrate's calibration.json is the same byte for byte with its
  # simulations run in turn, on two threads and over two MPI ranks (where built with MPI).
  rockdem_example_script(calibrate_ranks calibrate_ranks.sh
    $<TARGET_FILE:calibrate> ${CMAKE_CURRENT_BINARY_DIR}/examples/calibrate_ranks
    ${sweep_launcher})
endif()

# --- tutorials: the programs and tests of docs/tutorials/, and their pages' code blocks ---------
add_subdirectory(${PROJECT_SOURCE_DIR}/docs/tutorials/src ${CMAKE_CURRENT_BINARY_DIR}/tutorials)
