# Benchmarks: each bench/<name>.cc is an executable <name>, built with the project but never
# run by ctest (they print figures; they do not assert timings).
file(GLOB DEMCAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(source IN LISTS DEMCAL_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE demcal_runner)
endforeach()
