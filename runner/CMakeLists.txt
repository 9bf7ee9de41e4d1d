# demcal_runner: where the libraries meet (scenario registry <-> study catalog <-> store),
# the executors, the calibration driver and one file per command. The only target that
# links everything; the demcal executable is main.cc on top of it.
file(GLOB DEMCAL_RUNNER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
list(REMOVE_ITEM DEMCAL_RUNNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
# The MPI back end: runner/mpi/ when MPI is on, else the stub that refuses --mpi.
if(DEMCAL_WITH_MPI)
  list(REMOVE_ITEM DEMCAL_RUNNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_backend_none.cc)
  file(GLOB DEMCAL_RUNNER_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cc)
  list(APPEND DEMCAL_RUNNER_SOURCES ${DEMCAL_RUNNER_MPI_SOURCES})
endif()
add_library(demcal_runner STATIC ${DEMCAL_RUNNER_SOURCES})
add_dependencies(demcal_runner demcal_version_header)
target_include_directories(demcal_runner PUBLIC ${PROJECT_SOURCE_DIR} ${DEMCAL_GENERATED_DIR})
target_link_libraries(demcal_runner PUBLIC
  demcal_solver demcal_studies demcal_db PkgConfig::NLOPT CLI11::CLI11 Threads::Threads)
if(DEMCAL_WITH_MPI)
  target_link_libraries(demcal_runner PUBLIC MPI::MPI_C)
  # mpi.h from C++ would pull in the deprecated C++ bindings (and their library): the C API only.
  target_compile_definitions(demcal_runner PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()

add_executable(demcal main.cc)
target_link_libraries(demcal PRIVATE demcal_runner)
