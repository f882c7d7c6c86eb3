# One executable per examples/<name>.cpp, named <name> (build/examples/<name>); each links
# rockdem::io (the programs read config files and write their results).
# minimal.cpp is the one to read first (ctest examples.minimal runs it).
file(GLOB ROCKDEM_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS ROCKDEM_EXAMPLE_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE rockdem::io rockdem_warnings rockdem_sanitizers)
endforeach()
# The ensemble programs spread their runs over MPI ranks where MPI is found (ROCKDEM_HAVE_MPI).
if(ROCKDEM_HAVE_MPI)
  target_link_libraries(sweep PRIVATE rockdem_mpi)
  target_link_libraries(calibrate PRIVATE rockdem_mpi)
endif()
