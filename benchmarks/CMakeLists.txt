# One Google Benchmark executable per benchmarks/<name>.cpp: target benchmark.<name>, program
# build/benchmarks/<name>. Each source provides its own main (BENCHMARK_MAIN()).
# Skipped, with a message, when Google Benchmark is not installed.
#
# Plain programs (their own main, no Google Benchmark), built whether or not it is installed:
# peer_work (the peers' common job, its data in data/peers), accuracy_cost (the accuracy-cost
# study, docs/accuracy-cost.md; it needs Boost's headers for the Odeint adapter) and lean_loop
# (the paper's bond work as a plain hand-written loop, scripts/bench_vs_lean.sh's yardstick; it
# includes no rockdem header and takes only the benchmarks' flags).
set(ROCKDEM_PLAIN_BENCHMARKS peer_work accuracy_cost lean_loop fall_study coordination_study)
add_executable(benchmark.lean_loop ${CMAKE_CURRENT_SOURCE_DIR}/lean_loop.cpp)
set_target_properties(benchmark.lean_loop PROPERTIES OUTPUT_NAME lean_loop)
target_compile_features(benchmark.lean_loop PRIVATE cxx_std_20)
target_link_libraries(benchmark.lean_loop PRIVATE rockdem_warnings)
add_executable(benchmark.peer_work ${CMAKE_CURRENT_SOURCE_DIR}/peer_work.cpp)
set_target_properties(benchmark.peer_work PROPERTIES OUTPUT_NAME peer_work)
target_compile_definitions(benchmark.peer_work
  PRIVATE ROCKDEM_PEERS_COMMON="${CMAKE_CURRENT_SOURCE_DIR}/data/peers")
target_link_libraries(benchmark.peer_work PRIVATE rockdem::io rockdem_warnings)
# fall_study: the specimen's own collapse after the peak with the platen held still, under the
# dashpots or local damping, and the rollback's trials (docs/accuracy-cost.md, "Following the
# post-peak fall"; scripts/fall_study.sh).
add_executable(benchmark.fall_study ${CMAKE_CURRENT_SOURCE_DIR}/fall_study.cpp)
set_target_properties(benchmark.fall_study PROPERTIES OUTPUT_NAME fall_study)
target_link_libraries(benchmark.fall_study PRIVATE rockdem::io rockdem_warnings)
# coordination_study: E / E_p and nu against the packing's coordination (docs/packing-study.md).
add_executable(benchmark.coordination_study ${CMAKE_CURRENT_SOURCE_DIR}/coordination_study.cpp)
set_target_properties(benchmark.coordination_study PROPERTIES OUTPUT_NAME coordination_study)
target_link_libraries(benchmark.coordination_study PRIVATE rockdem::io rockdem_warnings)
find_package(Boost 1.70 QUIET)
if(Boost_FOUND)
  add_executable(benchmark.accuracy_cost ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_cost.cpp)
  set_target_properties(benchmark.accuracy_cost PROPERTIES OUTPUT_NAME accuracy_cost)
  target_link_libraries(benchmark.accuracy_cost PRIVATE rockdem::io Boost::headers
                                                    rockdem_warnings)
else()
  message(STATUS "rockdem: Boost not found; benchmarks/accuracy_cost is not built")
endif()

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "rockdem: Google Benchmark not found; benchmarks are not built")
  return()
endif()

file(GLOB ROCKDEM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(plain IN LISTS ROCKDEM_PLAIN_BENCHMARKS)
  list(REMOVE_ITEM ROCKDEM_BENCHMARK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${plain}.cpp)
endforeach()
foreach(source IN LISTS ROCKDEM_BENCHMARK_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(benchmark.${name} ${source})
  set_target_properties(benchmark.${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(benchmark.${name} PRIVATE rockdem::io benchmark::benchmark
                                              rockdem_warnings)
endforeach()

# ensemble: the sweep program (and mpirun, where sweep is built with MPI) on 16 short runs.
if(TARGET benchmark.ensemble)
  if(TARGET sweep)
    target_compile_definitions(benchmark.ensemble PRIVATE ROCKDEM_SWEEP="$<TARGET_FILE:sweep>")
    add_dependencies(benchmark.ensemble sweep paper_ucs)
    if(ROCKDEM_HAVE_MPI)
      target_compile_definitions(benchmark.ensemble PRIVATE ROCKDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
  else()
    set_target_properties(benchmark.ensemble PROPERTIES EXCLUDE_FROM_ALL ON)
    target_compile_definitions(benchmark.ensemble PRIVATE ROCKDEM_SWEEP="sweep")
  endif()
endif()
