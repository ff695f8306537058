# Builds the dislocation-glide LAMMPS plugin (a MODULE library for "plugin load") against the headers of a
# LAMMPS source tree, and registers the test suite with CTest. The plugin must be loaded by an lmp built from
# the same LAMMPS version with the same integer sizes and MPI (see docs/building.md).
cmake_minimum_required(VERSION 3.16)
# the project's version: the one line of VERSION (analysis/__init__.py reads it too; test_release_files.py checks
# CITATION.cff and CHANGELOG.md against it)
if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION")
  message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/VERSION is missing: it holds the project's version (MAJOR.MINOR.PATCH)")
endif()
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" _version_lines)
list(LENGTH _version_lines _version_count)
if(NOT _version_count EQUAL 1)
  message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/VERSION must hold one line MAJOR.MINOR.PATCH, not ${_version_count} lines")
endif()
string(STRIP "${_version_lines}" DISLOCATION_PLUGIN_VERSION)
if(NOT DISLOCATION_PLUGIN_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "${CMAKE_CURRENT_SOURCE_DIR}/VERSION holds '${DISLOCATION_PLUGIN_VERSION}', not MAJOR.MINOR.PATCH")
endif()
project(dislocation_plugin VERSION ${DISLOCATION_PLUGIN_VERSION} LANGUAGES CXX)
# a changed VERSION reconfigures an existing build tree
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION")

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed: use cmake -S . -B build")
endif()

# the bootstrap's LAMMPS releases (scripts/lammps-releases): the first line is the default
file(STRINGS "${CMAKE_SOURCE_DIR}/scripts/lammps-releases" _release_lines REGEX "^[^#]")
list(GET _release_lines 0 _default_line)
string(REGEX MATCH "^[^ \t]+" _default_release "${_default_line}")
set(LAMMPS_RELEASE "${_default_release}" CACHE STRING
    "release built by scripts/bootstrap whose source and lmp are the defaults of LAMMPS_SOURCE_DIR and LAMMPS_BINARY")
set(_release_deps "")
foreach(_line ${_release_lines})
  if(_line MATCHES "^${LAMMPS_RELEASE}[ \t]+([^ \t]+)")
    set(_release_deps "${CMAKE_SOURCE_DIR}/${CMAKE_MATCH_1}")
  endif()
endforeach()
if(NOT _release_deps)
  message(FATAL_ERROR "LAMMPS_RELEASE=${LAMMPS_RELEASE} is not in scripts/lammps-releases")
endif()
set(LAMMPS_SOURCE_DIR "${_release_deps}/lammps" CACHE PATH
    "LAMMPS source tree (top level, holding src/) of the lmp that loads the plugin")
set(LAMMPS_BINARY "${_release_deps}/prefix/bin/lmp" CACHE FILEPATH "lmp executable the tests run")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of that lmp: smallbig, bigbig or smallsmall")
set(MPIEXEC_EXTRA_FLAGS "" CACHE STRING "extra flags for mpirun in the tests (e.g. --allow-run-as-root)")
option(ENABLE_SANITIZERS "build the plugin with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammpsplugin.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree with src/lammps.h "
                      "and src/lammpsplugin.h (run scripts/bootstrap, or pass -D LAMMPS_SOURCE_DIR=...)")
endif()
# the tree's version as YYYYMMDD, from its version.h (#define LAMMPS_VERSION "4 Jul 2026"), for
# lammps_plugin/lammps_compat.h
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _version_line REGEX "^#define LAMMPS_VERSION ")
if(NOT _version_line MATCHES "\"([0-9]+) ([A-Z][a-z][a-z]) ([0-9][0-9][0-9][0-9])\"")
  message(FATAL_ERROR "no LAMMPS_VERSION \"D Mon YYYY\" in ${LAMMPS_SOURCE_DIR}/src/version.h")
endif()
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND _months "${CMAKE_MATCH_2}" _month)
math(EXPR LAMMPS_VERSION_NUMBER "${CMAKE_MATCH_3} * 10000 + (${_month} + 1) * 100 + ${CMAKE_MATCH_1}")
message(STATUS "LAMMPS version of ${LAMMPS_SOURCE_DIR}: ${LAMMPS_VERSION_NUMBER}")
if(LAMMPS_VERSION_NUMBER GREATER 20211231 AND LAMMPS_VERSION_NUMBER LESS 20250204)
  message(WARNING "LAMMPS ${LAMMPS_VERSION_NUMBER} is untested: the plugin is tested with 29 Sep 2021, "
                  "4 Feb 2025 and 4 Jul 2026, and some of the interfaces in lammps_compat.h changed between 2022 and 2025")
endif()
string(TOUPPER "${LAMMPS_SIZES}" _sizes)
if(NOT _sizes MATCHES "^(SMALLBIG|BIGBIG|SMALLSMALL)$")
  message(FATAL_ERROR "LAMMPS_SIZES must be smallbig, bigbig or smallsmall, not ${LAMMPS_SIZES}")
endif()

# C++17: LAMMPS 4 Jul 2026 requires it (its headers use [[nodiscard]], ...); 29 Sep 2021 builds with it too
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS CXX)

# pair granular/hmt's contact kernel, without LAMMPS: its instantiations for each instruction set, linked into
# the plugin and into the kernel's unit test (tests/unit). The only sources built with these flags: sqrt without
# errno and no FP traps let the kernel vectorise; none of them changes a value (no reassociation, no FMA
# contraction: results stay bitwise equal to stock)
add_library(granular_hmt_kernel OBJECT lammps_plugin/pair_granular_hmt_kernel.cpp)
set_target_properties(granular_hmt_kernel PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(granular_hmt_kernel PRIVATE -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(granular_hmt_kernel PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
endif()

# stock pair granular's generation in this tree: the 2023 rewrite (GranularModel, src/GRANULAR/granular_model.h)
# or before it. pair granular/hmt's lifecycle (PairGranularHMTBase) is the generation's directory, granular_2023/
# or granular_2021/: the one version switch of that style.
if(EXISTS "${LAMMPS_SOURCE_DIR}/src/GRANULAR/granular_model.h")
  set(_granular_generation 2023)
else()
  set(_granular_generation 2021)
endif()
message(STATUS "pair granular/hmt: lifecycle lammps_plugin/granular_${_granular_generation}")

add_library(dislocationplugin MODULE
  lammps_plugin/dislocation_plugin.cpp
  lammps_plugin/fix_dislocation_lattice.cpp
  lammps_plugin/fix_stress_wall_store.cpp
  lammps_plugin/fix_nve_sphere_2d.cpp
  lammps_plugin/fix_move_ramp.cpp
  lammps_plugin/fix_yield_drop.cpp
  lammps_plugin/fix_yield_peak.cpp
  lammps_plugin/compute_coord_mean.cpp
  lammps_plugin/compute_dislocation_core.cpp
  lammps_plugin/dislocation_core_rule.cpp
  lammps_plugin/compute_stress_wall.cpp
  lammps_plugin/pair_granular_hmt.cpp
  lammps_plugin/granular_${_granular_generation}/pair_granular_hmt_base.cpp)
target_include_directories(dislocationplugin PRIVATE "${LAMMPS_SOURCE_DIR}/src" lammps_plugin
                           lammps_plugin/granular_${_granular_generation})
target_compile_definitions(dislocationplugin PRIVATE LAMMPS_${_sizes}
                           DISLOCATION_LAMMPS_VERSION=${LAMMPS_VERSION_NUMBER}
                           DISLOCATION_PLUGIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(dislocationplugin PRIVATE granular_hmt_kernel MPI::MPI_CXX)
target_compile_options(dislocationplugin PRIVATE -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # fix move/ramp reproduces the decks' fix move variable formulas bitwise: no FMA contraction
  set_source_files_properties(lammps_plugin/fix_move_ramp.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
set_target_properties(dislocationplugin PROPERTIES PREFIX "" SUFFIX ".so")
if(ENABLE_SANITIZERS)
  foreach(_target dislocationplugin granular_hmt_kernel)
    target_compile_options(${_target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  endforeach()
  target_link_options(dislocationplugin PRIVATE -fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(tests)
