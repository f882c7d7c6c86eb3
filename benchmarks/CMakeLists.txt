# One Google Benchmark executable per benchmarks/<name>.cpp: target benchmark.<name>, program
# build/benchmarks/<name>. Each source provides its own main (BENCHMARK_MAIN()).
# Skipped, with a message, when Google Benchmark is not installed.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "rockdem: Google Benchmark not found; benchmarks are not built")
  return()
endif()

file(GLOB ROCKDEM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS ROCKDEM_BENCHMARK_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(benchmark.${name} ${source})
  set_target_properties(benchmark.${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(benchmark.${name} PRIVATE rockdem::rockdem benchmark::benchmark
                                                   rockdem_warnings)
endforeach()
