# Run a tutorial program: cmake -DPROGRAM=exe -DREGEX=re [-DARGS=a;b] -DWORK_DIR=dir -P run.cmake.
# The program runs in WORK_DIR (emptied first); it must exit with status 0 and print something
# that matches REGEX on stdout.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${PROGRAM} ${ARGS} WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} exited with ${rc}: ${err}")
endif()
if(NOT out MATCHES "${REGEX}")
  message(FATAL_ERROR "the output of ${PROGRAM} does not match '${REGEX}'")
endif()
