# Benchmarks: each bench/<name>.cc is an executable <name>, built with the project but never
# run by ctest (they print figures; they do not assert timings).
file(GLOB DEMCAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(DEMCAL_WITH_MPI)  # bench/mpi/: run under mpirun
  file(GLOB DEMCAL_BENCH_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cc)
  list(APPEND DEMCAL_BENCH_SOURCES ${DEMCAL_BENCH_MPI_SOURCES})
endif()
foreach(source IN LISTS DEMCAL_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE demcal_runner)
  # Benchmarks that time whole commands run the built binary (and mpirun, when there is one).
  target_compile_definitions(${name} PRIVATE DEMCAL_BINARY="$<TARGET_FILE:demcal>"
                                             DEMCAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endforeach()
