# The tutorials of docs/tutorials/: each program is built and run by ctest (tutorials.<name>: exit
# status 0 and its output matching what the page says it prints), the bond law's test is a
# doctest executable (tutorials.bond_law_test), and tutorials.snippets checks that every C++ block
# of every page is, line for line, the region of the source file it names.
# Included from tests/CMakeLists.txt (rockdem_add_test, rockdem_test_main).

# rockdem_tutorial(<name> <regex> [args...]): the program <name>.cpp, run with args from its own
# build directory; its stdout must match <regex>.
function(rockdem_tutorial name regex)
  add_executable(tutorial_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(tutorial_${name} PRIVATE rockdem::io rockdem_warnings
                                            rockdem_sanitizers)
  target_compile_options(tutorial_${name} PRIVATE
    $<$<AND:$<CXX_COMPILER_ID:GNU,Clang,AppleClang>,$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>>:-O2>)
  add_test(NAME tutorials.${name}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tutorial_${name}> "-DREGEX=${regex}"
      "-DARGS=${ARGN}" -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
  set_tests_properties(tutorials.${name} PROPERTIES TIMEOUT ${ROCKDEM_TEST_TIMEOUT}
                                                    LABELS tutorials)
  if(ROCKDEM_SANITIZE)
    set_property(TEST tutorials.${name} APPEND PROPERTY ENVIRONMENT
      "UBSAN_OPTIONS=print_stacktrace=1")
  endif()
endfunction()

set(class "(class_II?|failed_beyond_control)") # measure::to_string of the verdict
rockdem_tutorial(bond_law "timoshenko +UCS +[0-9.]+ MPa.*${class}.*\nlinear +UCS +[0-9.]+ MPa.*${class}")
rockdem_tutorial(brazilian "sigma_t [0-9.]+ MPa")
rockdem_tutorial(packing "lattice: 2[0-9][0-9] disks.*UCS [0-9.]+ MPa")
rockdem_tutorial(paraview "wrote 1?[0-9] frames")

rockdem_add_test(tutorials.bond_law_test ${CMAKE_CURRENT_SOURCE_DIR}/bond_law_test.cpp)
set_tests_properties(tutorials.bond_law_test PROPERTIES LABELS tutorials)

find_program(ROCKDEM_BASH bash REQUIRED)
add_test(NAME tutorials.snippets
  COMMAND ${ROCKDEM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.sh
    ${PROJECT_SOURCE_DIR}/docs/tutorials)
set_tests_properties(tutorials.snippets PROPERTIES TIMEOUT 60 LABELS tutorials)
