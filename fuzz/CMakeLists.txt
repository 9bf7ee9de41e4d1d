# libFuzzer targets (DEMCAL_FUZZ=ON, clang only; scripts/fuzz.sh builds them in build/fuzz).
# Only the libraries a target needs are built: study_fuzzer gets the solver for the real
# scenario catalog and runner/scenario_catalog.cc, which turns it into a studies::Catalog.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEMCAL_FUZZ needs clang (CXX=clang++-14); ${CMAKE_CXX_COMPILER_ID} has no libFuzzer")
endif()

add_executable(study_fuzzer study_fuzzer.cc ${PROJECT_SOURCE_DIR}/runner/scenario_catalog.cc)
add_dependencies(study_fuzzer demcal_version_header)
target_include_directories(study_fuzzer PRIVATE ${PROJECT_SOURCE_DIR} ${DEMCAL_GENERATED_DIR})
target_link_libraries(study_fuzzer PRIVATE demcal_solver demcal_studies)

add_executable(units_fuzzer units_fuzzer.cc)
target_link_libraries(units_fuzzer PRIVATE demcal_studies)

foreach(t study_fuzzer units_fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
