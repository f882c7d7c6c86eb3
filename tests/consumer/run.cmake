# Runs the consumer project in tests/consumer against this rockdem (ctest consumer.<MODE>).
#   cmake -DMODE=find_package|add_subdirectory -DROCKDEM_SOURCE_DIR=... -DROCKDEM_BINARY_DIR=...
#         -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... [-DCONFIG=...] [-DGENERATOR=...]
#         [-DCXX_COMPILER=...] [-DEigen3_DIR=...] [-Dnlohmann_json_DIR=...] -P run.cmake
# find_package:     install ROCKDEM_BINARY_DIR into WORK_DIR/prefix, build the consumer against it.
# add_subdirectory: build the consumer with add_subdirectory(ROCKDEM_SOURCE_DIR).
# Either way the consumer's programs, app and app_io, must run and return 0.
cmake_minimum_required(VERSION 3.21)

foreach(var IN ITEMS MODE ROCKDEM_SOURCE_DIR ROCKDEM_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer.${MODE}: ${what} failed (${result}): ${ARGN}")
  endif()
endfunction()

# Start clean so that nothing left from an earlier run can hide a missing file.
file(REMOVE_RECURSE ${WORK_DIR})
set(build_dir ${WORK_DIR}/build)
set(configure_args -S ${CONSUMER_SOURCE_DIR} -B ${build_dir} -DCMAKE_BUILD_TYPE=${CONFIG})
if(GENERATOR)
  list(APPEND configure_args -G ${GENERATOR})
endif()
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(Eigen3_DIR)
  list(APPEND configure_args -DEigen3_DIR=${Eigen3_DIR})
endif()
if(nlohmann_json_DIR)
  list(APPEND configure_args -Dnlohmann_json_DIR=${nlohmann_json_DIR})
endif()

if(MODE STREQUAL "find_package")
  set(prefix ${WORK_DIR}/prefix)
  run_step("install" ${CMAKE_COMMAND} --install ${ROCKDEM_BINARY_DIR} --prefix ${prefix}
           --config ${CONFIG})
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix})
elseif(MODE STREQUAL "add_subdirectory")
  list(APPEND configure_args -DROCKDEM_SOURCE_DIR=${ROCKDEM_SOURCE_DIR})
else()
  message(FATAL_ERROR "run.cmake: unknown MODE '${MODE}'")
endif()

run_step("configure" ${CMAKE_COMMAND} ${configure_args})
run_step("build" ${CMAKE_COMMAND} --build ${build_dir} --config ${CONFIG})

foreach(program IN ITEMS app app_io)
  find_program(${program}_path NAMES ${program} PATHS ${build_dir} ${build_dir}/${CONFIG}
               NO_DEFAULT_PATH REQUIRED)
  run_step("running ${program}" ${${program}_path})
endforeach()
message(STATUS "consumer.${MODE}: ok")
