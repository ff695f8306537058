#!/usr/bin/env bash
# The plugin built with AddressSanitizer + UndefinedBehaviorSanitizer, loaded into the project's lmp (the
# runtimes preloaded into lmp only), runs the plugin's own test files clean: any ASan/UBSan report aborts lmp
# and fails them. core_rule_check (compute dislocation/core's rule without LAMMPS) is built with them too.
set -euo pipefail
build="$PLUGIN_BUILD_DIR/sanitize"    # one per plugin build, i.e. per LAMMPS release
cmake -S "$PROJECT_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DENABLE_SANITIZERS=on -DLAMMPS_RELEASE="$LAMMPS_RELEASE" \
  -DLAMMPS_SOURCE_DIR="$LAMMPS_SOURCE_DIR" -DLAMMPS_BINARY="$LMP_BINARY" >"$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target dislocationplugin core_rule_check -j 2 >"$build.build.log" 2>&1 || { cat "$build.build.log"; exit 1; }
asan=$(gcc -print-file-name=libasan.so)
ubsan=$(gcc -print-file-name=libubsan.so)
[ -f "$asan" ] && [ -f "$ubsan" ] || { echo "FAIL: sanitizer runtimes not found ($asan, $ubsan)"; exit 1; }
export LMP_PRELOAD="$asan:$ubsan"
# max_malloc_fill_size=0: ASan's 0xbe fill of new allocations is off, because stock LAMMPS 29Sep2021 reads
# uninitialised memory when pair granular is taken from a restart file (valgrind: PairGranular::init_style;
# under the fill, FixNeighHistory then asks for absurd page sizes). Bounds, use-after-free and UB checks stay.
# Leak checks are off: LAMMPS and Open MPI keep allocations until exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:halt_on_error=1:max_malloc_fill_size=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export DISLOCATION_PLUGIN="$build/dislocationplugin.so"
export CORE_RULE_CHECK="$build/tests/core_rule_check"
cd "$PROJECT_ROOT"
/usr/bin/python3 -m pytest -q -p no:cacheprovider "$@" \
  tests/python/plugin/test_fix_dislocation_lattice.py tests/python/plugin/test_compute_coord_mean.py \
  tests/python/plugin/test_compute_stress_wall.py tests/python/plugin/test_pair_granular_hmt.py \
  tests/python/plugin/test_fix_move_ramp.py tests/python/plugin/test_fix_yield_drop.py \
  tests/python/plugin/test_compute_dislocation_core.py tests/python/plugin/test_core_rule.py
