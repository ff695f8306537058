#!/usr/bin/env bash
# The project's lmp has GRANULAR, PLUGIN and MPI, and runs a granular system on 2 MPI ranks.
set -euo pipefail
help=$("$LMP_BINARY" -h)
packages=$(sed -n '/^Installed packages:/,/^List of individual style/p' <<<"$help")
for pkg in GRANULAR PLUGIN; do
  grep -qw "$pkg" <<<"$packages" || { echo "FAIL: lmp lacks package $pkg"; exit 1; }
done
grep -q '^MPI v[0-9]' <<<"$help" || { echo "FAIL: lmp is not an MPI build"; exit 1; }
grep -qi 'MPI STUBS' <<<"$help" && { echo "FAIL: lmp uses MPI STUBS"; exit 1; }

tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/in.two" <<'LMP'
dimension 2
boundary p p p
atom_style sphere
comm_modify vel yes
lattice sq 1.0
region box block 0 8 0 8 -0.5 0.5
create_box 1 box
create_atoms 1 box
pair_style granular
pair_coeff * * hertz/material 1e5 0.6 0.45 tangential mindlin NULL 1.0 0.5 damping tsuji
fix 1 all nve/sphere
fix 2 all enforce2d
run 10
LMP
out=$(cd "$tmp" && $MPIEXEC $MPIEXEC_EXTRA_FLAGS -np 2 "$LMP_BINARY" -in in.two -log none)
grep -q 'on 2 procs' <<<"$out" || { echo "FAIL: run did not use 2 MPI ranks"; echo "$out"; exit 1; }
grep -q 'Total wall time' <<<"$out" || { echo "FAIL: 2-rank run did not finish"; echo "$out"; exit 1; }
echo "lmp has GRANULAR, PLUGIN, MPI and ran on 2 ranks"
