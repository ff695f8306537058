# Sourced by scripts/bootstrap, scripts/test and scripts/demo (with $root set): the LAMMPS releases of
# scripts/lammps-releases, the one place their paths are written.

# every release, the default first
release_names() { awk '!/^#/ && NF { print $1 }' "$root/scripts/lammps-releases"; }

# the release LAMMPS_RELEASE names, else the default
release_selected() { echo "${LAMMPS_RELEASE:-$(release_names | head -n 1)}"; }

# release_dirs NAME: sets deps (its dependencies directory) and build (the plugin's build directory), absolute
release_dirs() {
  local line
  line=$(awk -v r="$1" '!/^#/ && $1 == r' "$root/scripts/lammps-releases")
  if [ -z "$line" ]; then
    echo "unknown LAMMPS_RELEASE=$1 (scripts/lammps-releases has: $(release_names | tr '\n' ' '))" >&2
    return 1
  fi
  read -r _ deps build <<<"$line"
  deps=$root/$deps
  build=$root/$build
}
