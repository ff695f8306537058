# Test registration. LAMMPS-driven checks are shell or pytest scripts run with the project's lmp and plugin;
# pytest always runs under Debian's /usr/bin/python3 (the python3 first on PATH may lack the packages).
set(PYTHON_FOR_TESTS "/usr/bin/python3" CACHE FILEPATH "Python interpreter with Debian's numpy/pytest/ase/MDAnalysis")
set(TEST_ENV
  "LMP_BINARY=${LAMMPS_BINARY}"
  "DISLOCATION_PLUGIN=$<TARGET_FILE:dislocationplugin>"
  "MPIEXEC=${MPIEXEC_EXECUTABLE}"
  "MPIEXEC_EXTRA_FLAGS=${MPIEXEC_EXTRA_FLAGS}"
  "PROJECT_ROOT=${CMAKE_SOURCE_DIR}"
  "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR}"
  "LAMMPS_RELEASE=${LAMMPS_RELEASE}"
  "PLUGIN_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "PYTHONPATH=${CMAKE_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# compute dislocation/core's rule on dump frames, without LAMMPS: python/plugin/test_core_rule.py compares it with
# analysis/measures/core.py
add_executable(core_rule_check cpp/core_rule_check.cpp ${CMAKE_SOURCE_DIR}/lammps_plugin/dislocation_core_rule.cpp)
target_include_directories(core_rule_check PRIVATE ${CMAKE_SOURCE_DIR}/lammps_plugin)
target_compile_options(core_rule_check PRIVATE -Wall -Wextra)
if(ENABLE_SANITIZERS)
  target_compile_options(core_rule_check PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(core_rule_check PRIVATE -fsanitize=address,undefined)
endif()
list(APPEND TEST_ENV "CORE_RULE_CHECK=$<TARGET_FILE:core_rule_check>")

foreach(script lmp_features plugin_load sanitizers)
  add_test(NAME ${script} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_${script}.sh)
  set_tests_properties(${script} PROPERTIES ENVIRONMENT "${TEST_ENV}" TIMEOUT 1200)
endforeach()

file(GLOB_RECURSE PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(file ${PYTHON_TESTS})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME py_${name}
           COMMAND ${PYTHON_FOR_TESTS} -m pytest -q -rs -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(py_${name} PROPERTIES ENVIRONMENT "${TEST_ENV}" TIMEOUT 1200)
endforeach()

# pair granular/hmt's contact kernel against stock's formula on random contacts: no LAMMPS, the plugin's own
# kernel objects; no FMA contraction in the reference either (the comparison is exact)
add_executable(test_granular_hmt_kernel unit/test_granular_hmt_kernel.cpp)
target_include_directories(test_granular_hmt_kernel PRIVATE ${CMAKE_SOURCE_DIR}/lammps_plugin)
target_link_libraries(test_granular_hmt_kernel PRIVATE granular_hmt_kernel)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_granular_hmt_kernel PRIVATE -Wall -Wextra -ffp-contract=off)
endif()
add_test(NAME pair_granular_hmt_kernel COMMAND test_granular_hmt_kernel)
set_tests_properties(pair_granular_hmt_kernel PROPERTIES TIMEOUT 60)
