#!/bin/bash
# The two commands of the README quick start:
#   bash cmake/superbuild.sh run    build LAMMPS with our pair style, run the flagship example
#   bash cmake/superbuild.sh test   build everything, run the whole CTest suite
# Each installs the Debian packages it needs, fetches LAMMPS if not cached,
# configures once and builds incrementally. BUILD_DIR (default: build) and
# CMAKE_ARGS (e.g. "-D LAMMPS_SOURCE_DIR=/path/to/lammps") are honoured.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$here/build}
jobs=$(nproc)
mode=${1:-}

packages=(cmake make g++ tar gzip ccache libopenmpi-dev openmpi-bin libeigen3-dev
          libgtest-dev libgmock-dev libyaml-dev libpng-dev zlib1g-dev python3)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "superbuild: installing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  # configure unless an earlier configuration finished (a failed one leaves a cache behind
  # but no build files)
  if [ ! -f "$build/CMakeCache.txt" ] || { [ ! -f "$build/Makefile" ] && [ ! -f "$build/build.ninja" ]; }; then
    # shellcheck disable=SC2086
    cmake -S "$here" -B "$build" -D CMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
  fi
  cmake --build "$build" --parallel "$jobs" "$@"
}

# mpirun as root needs an explicit permission; more ranks than cores need oversubscribe
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1

case "$mode" in
  run)
    install_missing
    configure_and_build --target lmp
    example=$here/examples/flagship
    out=$build/flagship
    mkdir -p "$out"
    cd "$out"
    echo "superbuild: running $example/in.flagship on $jobs MPI ranks in $out"
    mpirun -np "$jobs" "$build/lmp" -in "$example/in.flagship"
    echo "superbuild: log, dump and images are in $out"
    ;;
  test)
    install_missing
    configure_and_build
    ctest --test-dir "$build" --output-on-failure --timeout 1200 -j "$jobs"
    ;;
  *)
    echo "usage: bash cmake/superbuild.sh run|test" >&2
    exit 2
    ;;
esac
