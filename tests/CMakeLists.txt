# One GoogleTest executable per test file: tests/<library>/<unit>_test.cc becomes
# test_<library>_<unit>, linked to that library only (runner/ and cli/ tests get the runner),
# so a test cannot lean on a library its unit may not use.
include(GoogleTest)
find_package(GTest REQUIRED)

# A test's time limit: 600 s in a plain build. Instrumented builds run the same work 5-15
# times slower (ASan+UBSan at -O1, TSan), and the end-to-end calibration on the quick Charpy
# bar (53 s in Release) ran past 600 s under ASan in CI (stop 23), so there the limit is
# 1800 s: it is there to catch a hang, not to time the instrumentation.
if(DEMCAL_SANITIZE OR DEMCAL_TSAN OR DEMCAL_FUZZ)
  set(demcal_test_timeout 1800)
else()
  set(demcal_test_timeout 600)
endif()

function(demcal_add_test_folder folder library)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  foreach(source IN LISTS test_sources)
    get_filename_component(unit ${source} NAME_WE)
    set(target test_${folder}_${unit})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${library} GTest::gtest GTest::gtest_main)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      DEMCAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      DEMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      DEMCAL_BINARY="$<TARGET_FILE:demcal>"
      DEMCAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    if(folder STREQUAL "cli" OR folder STREQUAL "mpi")
      add_dependencies(${target} demcal)  # command-line and MPI tests run the built binary
    endif()
    # Files named *_long_test.cc hold validations that run for minutes: they get the ctest
    # label 'long', which the default run leaves out (scripts/test.sh runs ctest -LE long).
    if(unit MATCHES "_long_test$")
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 3600 LABELS long)
    else()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${demcal_test_timeout})
    endif()
  endforeach()
endfunction()

demcal_add_test_folder(solver demcal_solver)
demcal_add_test_folder(studies demcal_studies)
demcal_add_test_folder(db demcal_db)
demcal_add_test_folder(runner demcal_runner)
demcal_add_test_folder(cli demcal_runner)
# The MPI back end's tests run `mpirun ... demcal run --mpi`: only in a build with MPI.
if(DEMCAL_WITH_MPI)
  demcal_add_test_folder(mpi demcal_runner)
endif()

# The layering rule as a test too, so a violation shows in ctest's summary.
add_test(NAME layering.solver_studies_db_include_only_what_they_may
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})

# Issue 21: `cmake --install` into a temporary prefix gives a demcal that runs from there, with
# the example studies and the docs under share/doc/demcal (a CMake script: no network, seconds).
add_test(NAME install.into_a_temporary_prefix_runs_demcal_version
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DVERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.into_a_temporary_prefix_runs_demcal_version PROPERTIES TIMEOUT 120)

# Issue 21: examples/python/read_study.py (pandas, h5py) against a two-point tensile study that
# the built demcal makes, its output checked against demcal's own readers, and docs/python.md's
# blocks against the script. Debian's python3, which has python3-pandas and python3-h5py.
add_test(NAME python.read_study_example_reads_results_series_and_snapshots
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/examples/read_study_test.py
                 --demcal $<TARGET_FILE:demcal> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(python.read_study_example_reads_results_series_and_snapshots PROPERTIES TIMEOUT 120)
