# demcal_runner: where the libraries meet (scenario registry <-> study catalog <-> store),
# the executors, the calibration driver and one file per command. The only target that
# links everything; the demcal executable is main.cc on top of it.
file(GLOB DEMCAL_RUNNER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cc)
list(REMOVE_ITEM DEMCAL_RUNNER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(demcal_runner STATIC ${DEMCAL_RUNNER_SOURCES})
add_dependencies(demcal_runner demcal_version_header)
target_include_directories(demcal_runner PUBLIC ${PROJECT_SOURCE_DIR} ${DEMCAL_GENERATED_DIR})
target_link_libraries(demcal_runner PUBLIC
  demcal_solver demcal_studies demcal_db PkgConfig::NLOPT CLI11::CLI11 Threads::Threads)

add_executable(demcal main.cc)
target_link_libraries(demcal PRIVATE demcal_runner)
