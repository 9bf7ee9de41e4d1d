# demcal_solver: the DEM physics. Eigen (and OpenMP when found) only: no JSON, SQLite,
# HDF5 or NLopt here (scripts/check-layering.sh enforces it at every build).
file(GLOB DEMCAL_SOLVER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cc)
add_library(demcal_solver STATIC ${DEMCAL_SOLVER_SOURCES})
target_include_directories(demcal_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(demcal_solver PUBLIC Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(demcal_solver PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(demcal_solver PUBLIC DEMCAL_HAVE_OPENMP=1)
endif()
# The rod pass's AVX2 and scalar kernels must round alike (solver/rod_pass.h): no FMA
# contraction in either, whatever -march a build adds.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/rod_pass.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The same for the drift's two kernels (solver/drift_kernel.h).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/drift_kernel.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Likewise the beam pass's AVX2 and baseline clones (solver/beam_bonds.cc). Its batch loop
# vectorises with -fno-math-errno (sqrt's result is the same; errno is not set) and
# -fno-trapping-math (the same values; the compiler may compute the periodic image's division
# where the source selects it away, as floating-point exceptions are not trapped anyway).
# The batch loop's quiet-bond test combines its conditions with & on purpose (no branches, so
# it vectorises); clang would warn about each, so that one warning is off for this file.
# Its four-bond vectors (Lanes) live in inline functions of the file's own: the compilers'
# warning that passing one by value is another ABI without AVX concerns calls between
# translation units, which these never are, so -Wpsabi is off for this file.
set(demcal_beam_options "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-Wno-psabi")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(APPEND demcal_beam_options "-Wno-bitwise-instead-of-logical")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/beam_bonds.cc PROPERTIES COMPILE_OPTIONS
                            "${demcal_beam_options}")
