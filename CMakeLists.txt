# Builds the dislocation-glide LAMMPS plugin (a MODULE library for "plugin load") against the headers of a
# LAMMPS source tree, and registers the test suite with CTest. The plugin must be loaded by an lmp built from
# the same LAMMPS version with the same integer sizes and MPI (see docs/building.md).
cmake_minimum_required(VERSION 3.16)
project(dislocation_plugin VERSION 0.1 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed: use cmake -S . -B build")
endif()

set(LAMMPS_SOURCE_DIR "${CMAKE_SOURCE_DIR}/.deps/lammps" CACHE PATH
    "LAMMPS source tree (top level, holding src/) of the lmp that loads the plugin")
set(LAMMPS_BINARY "${CMAKE_SOURCE_DIR}/.deps/prefix/bin/lmp" CACHE FILEPATH "lmp executable the tests run")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of that lmp: smallbig, bigbig or smallsmall")
set(MPIEXEC_EXTRA_FLAGS "" CACHE STRING "extra flags for mpirun in the tests (e.g. --allow-run-as-root)")
option(ENABLE_SANITIZERS "build the plugin with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammpsplugin.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree with src/lammps.h "
                      "and src/lammpsplugin.h (run scripts/bootstrap, or pass -D LAMMPS_SOURCE_DIR=...)")
endif()
string(TOUPPER "${LAMMPS_SIZES}" _sizes)
if(NOT _sizes MATCHES "^(SMALLBIG|BIGBIG|SMALLSMALL)$")
  message(FATAL_ERROR "LAMMPS_SIZES must be smallbig, bigbig or smallsmall, not ${LAMMPS_SIZES}")
endif()

set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS CXX)

add_library(dislocationplugin MODULE
  lammps_plugin/dislocation_plugin.cpp
  lammps_plugin/fix_dislocation_lattice.cpp
  lammps_plugin/fix_stress_wall_store.cpp
  lammps_plugin/compute_coord_mean.cpp
  lammps_plugin/compute_dislocation_core.cpp
  lammps_plugin/compute_stress_wall.cpp
  lammps_plugin/pair_granular_hmt.cpp)
target_include_directories(dislocationplugin PRIVATE "${LAMMPS_SOURCE_DIR}/src")
target_compile_definitions(dislocationplugin PRIVATE LAMMPS_${_sizes})
target_link_libraries(dislocationplugin PRIVATE MPI::MPI_CXX)
target_compile_options(dislocationplugin PRIVATE -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # sqrt without errno and no FP traps let the pair granular/hmt contact kernel vectorise; none of
  # these changes a value (no reassociation, no FMA contraction: results stay bitwise equal to stock)
  set_source_files_properties(lammps_plugin/pair_granular_hmt.cpp PROPERTIES
                              COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
set_target_properties(dislocationplugin PROPERTIES PREFIX "" SUFFIX ".so")
if(ENABLE_SANITIZERS)
  target_compile_options(dislocationplugin PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(dislocationplugin PRIVATE -fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(tests)
