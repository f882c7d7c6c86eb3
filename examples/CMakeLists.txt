# One executable per examples/<name>.cpp, named <name> (build/examples/<name>).
file(GLOB ROCKDEM_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS ROCKDEM_EXAMPLE_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE rockdem::rockdem rockdem_warnings rockdem_sanitizers)
endforeach()
