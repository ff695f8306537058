#!/usr/bin/env bash
# The plugin loads into the project's lmp and registers every style it provides.
set -euo pipefail
out=$(printf 'plugin load %s\nplugin list\n' "$DISLOCATION_PLUGIN" | "$LMP_BINARY" -log none -echo none)
styles=("fix style plugin dislocation/lattice" "fix style plugin STRESS/WALL/STORE" "fix style plugin nve/sphere/2d"
        "fix style plugin move/ramp" "fix style plugin yield/drop" "fix style plugin yield/peak"
        "compute style plugin coord/mean" "compute style plugin dislocation/core"
        "compute style plugin stress/wall" "pair style plugin granular/hmt")
for style in "${styles[@]}"; do
  grep -qF "$style" <<<"$out" || { echo "FAIL: '$style' missing from plugin list"; echo "$out"; exit 1; }
done
n=$(grep -c 'style plugin' <<<"$out")
[ "$n" -eq ${#styles[@]} ] || { echo "FAIL: expected ${#styles[@]} plugin styles, found $n"; echo "$out"; exit 1; }
echo "plugin registers its ${#styles[@]} styles"
