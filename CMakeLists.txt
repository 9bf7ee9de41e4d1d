cmake_minimum_required(VERSION 3.25)
project(demcal VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Parameter studies and calibration of a DEM model of metal cutting")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEMCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEMCAL_WERROR "Treat compiler warnings as errors" OFF)
option(DEMCAL_OPENMP "Use OpenMP threads inside the solver when available" ON)
option(DEMCAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DEMCAL_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(DEMCAL_MPI "Build the MPI back end (demcal run --mpi) when MPI is found" ON)
option(DEMCAL_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(DEMCAL_TSAN "Build with ThreadSanitizer (clang + LLVM libomp; scripts/tsan.sh)" OFF)

# Developers who run several builds side by side (worktrees, sanitizer builds) reuse
# object files through ccache when it is installed; CI's clean machine has none and
# builds as before.
find_program(DEMCAL_CCACHE_PROGRAM ccache)
if(DEMCAL_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DEMCAL_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${DEMCAL_CCACHE_PROGRAM})
endif()

# Every project target gets the same warnings; third-party headers come in as SYSTEM
# through their imported targets, so -Wpedantic stays about our own code.
add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 at -O3 reports a false -Wrestrict inside libstdc++ for `"text" + std::string`
  # (GCC bug 105651, fixed in 13); it says nothing about our code.
  add_compile_options(-Wno-restrict)
endif()
if(DEMCAL_WERROR)
  add_compile_options(-Werror)
endif()
if(DEMCAL_SANITIZE)
  # -O1, as AddressSanitizer's documentation advises for reasonable speed: at -O0 (plain Debug)
  # the Charpy scenario tests ran past their 600 s timeout in CI. Frame pointers stay, so the
  # reports keep their stacks.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DEMCAL_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(DEMCAL_FUZZ)
  # Every library gets libFuzzer's coverage hooks and ASan+UBSan; only the fuzzer executables
  # link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # -O3 lets GCC vectorise the structure-of-arrays loops of the solver; no -ffast-math:
  # results must be reproducible and NaN checks must work.
  add_compile_options(-O3)
endif()

# ---- dependencies: Debian 12 packages only (scripts/install-deps.sh) -------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 3.40 REQUIRED)
find_package(HDF5 1.10 REQUIRED COMPONENTS C)
find_package(CLI11 2.0 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx>=2.7)
find_package(Threads REQUIRED)
if(DEMCAL_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
endif()
# MPI (issue 7): the C API only (the C++ bindings are deprecated), used by runner/mpi/ alone.
# Without it everything builds as before and `--mpi` says how to get it.
set(DEMCAL_WITH_MPI OFF)
if(DEMCAL_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(DEMCAL_WITH_MPI ON)
  else()
    message(STATUS "MPI not found (libopenmpi-dev): demcal builds without its MPI back end")
  endif()
endif()

# HDF5's FindHDF5 gives variables, not a target in CMake 3.25 for every layout: wrap them.
add_library(demcal_hdf5 INTERFACE)
target_include_directories(demcal_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(demcal_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(demcal_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})

# ---- version and commit, refreshed at every build (not only at configure) -------------
set(DEMCAL_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(demcal_version_header
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${DEMCAL_GENERATED_DIR}/demcal_version.h
          -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/scripts/git-version.cmake
  BYPRODUCTS ${DEMCAL_GENERATED_DIR}/demcal_version.h
  COMMENT "Recording version and git commit")

# ---- layering: solver/ must not see JSON, SQLite, HDF5, NLopt or MPI -----------------
add_custom_target(demcal_check_layering ALL
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-layering.sh ${CMAKE_SOURCE_DIR}
  COMMENT "Checking that solver/, studies/ and db/ include only what they may")

add_subdirectory(solver)
add_subdirectory(studies)
add_subdirectory(db)
add_subdirectory(runner)

# ---- install and package (issue 21) ----------------------------------------------------
# `cmake --install build/release` (prefix /usr/local, or --prefix DIR) puts demcal on the PATH
# and the example studies, the docs and the Python example in share/doc/demcal, laid out as
# in the repository (README.md, docs/, studies/examples/, examples/python/), so every relative
# link of the README and the docs still resolves there. `cpack -G DEB` in the build folder
# packs the same files for /usr as build/release/demcal_<version>_<arch>.deb.
include(GNUInstallDirs)
# Installing and packing need the demcal binary only: cpack (and `make install`) do not first
# build every test and benchmark. Build demcal before: cmake --build build/release --target demcal.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
# The build links HDF5 and MPI from folders outside the linker's defaults (Debian's
# hdf5/serial, openmpi/lib; a cluster's own MPI under /opt): the installed binary keeps those
# folders in its RUNPATH, as the build tree's does, instead of losing them at install.
set_target_properties(demcal PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS demcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES studies/study.schema.json DESTINATION ${CMAKE_INSTALL_DOCDIR}/studies)
install(DIRECTORY studies/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/studies/examples
        FILES_MATCHING PATTERN "*.json")
install(DIRECTORY examples/python/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/python
        FILES_MATCHING PATTERN "*.py")

set(DEMCAL_PACKAGE_MAINTAINER "demcal maintainers <maintainers@users.noreply.demcal.example>"
    CACHE STRING "Maintainer field of the Debian package (cpack -G DEB)")
set(CPACK_PACKAGE_NAME demcal)
set(CPACK_PACKAGE_VENDOR "demcal maintainers")
set(CPACK_PACKAGE_CONTACT "${DEMCAL_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
string(CONCAT CPACK_PACKAGE_DESCRIPTION  # the Debian control file's lines stay under 80 columns
  "demcal runs parameter studies and calibrations of a Discrete Element Method\n"
  "model of metal cutting: a workpiece of spheres joined by elastic-plastic rods\n"
  "that yield, harden and break, checked in virtual tensile, Charpy and orthogonal\n"
  "cutting experiments and tuned with NLopt until simulation and measurement agree.\n"
  "Results go to an SQLite database with one HDF5 file per point; a study spreads\n"
  "over the nodes of a cluster through MPI (demcal run --mpi).")
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR})  # the .deb lands in the build folder, wherever cpack runs
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)           # demcal_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${DEMCAL_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends: dpkg-shlibdeps (dpkg-dev) reads the libraries the binary links (libhdf5, libsqlite3,
# libnlopt-cxx, libgomp, libopenmpi, libc, libstdc++) and names their Debian packages.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")  # demcal plot and demcal report
if(DEMCAL_WITH_MPI)
  string(APPEND CPACK_DEBIAN_PACKAGE_RECOMMENDS ", openmpi-bin")  # mpirun, for demcal run --mpi
endif()
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-pandas, python3-h5py")  # examples/python, docs/python.md
include(CPack)

if(DEMCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMCAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DEMCAL_FUZZ)
  add_subdirectory(fuzz)
endif()
