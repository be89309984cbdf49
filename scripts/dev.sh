#!/usr/bin/env bash
# shockdem set-up and entry point for a fresh Debian 12 machine (run as root, or with sudo available).
#
#   bash scripts/dev.sh run [shockdem verify options]   install what is missing, build (Release), run `shockdem verify`
#   bash scripts/dev.sh test [ctest options]            install what is missing, build (Release), run the test suite,
#                                                       then build the MPI variant in build-mpi/ and run its mpi tests
#   bash scripts/dev.sh build                           install what is missing and build only
#   bash scripts/dev.sh mpi                             install OpenMPI too, build the MPI variant in build-mpi/
#   bash scripts/dev.sh sanitize [ctest options]        ASan + UBSan build in build-san/, run the test suite there
#
# Idempotent: packages already installed are not reinstalled, and the build is incremental.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SHOCKDEM_BUILD_DIR:-$repo/build}
jobs=$(nproc 2>/dev/null || echo 2)

# Debian packages (README "Dependencies"): what `run` and `build` need (the build, `shockdem verify` and its figures,
# the plotting scripts), and what only the test suite adds: python3-mpmath (the independent reference implementation,
# test reference:table_fresh), hdf5-tools (h5diff in the restart tests), paraview and python3-paraview (pvpython for
# the ParaView XDMF check, test paraview:xdmf; ~540 MB with their dependencies, so `run` does not install them).
# libopenmpi-dev and openmpi-bin: the MPI build (-DSHOCKDEM_MPI=ON in build-mpi/, docs/mpi.md), whose tests (label mpi)
# `test` runs under mpirun after the serial suite; the serial build, the default, needs no MPI. ccache: the two builds
# differ in one source file (src/ranks/ranks.cpp), so where ccache is installed the second compiles little.
packages=(
  build-essential cmake pkg-config
  libsundials-dev libeigen3-dev libgsl-dev libhdf5-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev catch2 libcereal-dev
  python3 python3-matplotlib python3-numpy python3-h5py
)
test_packages=(python3-mpmath hdf5-tools paraview python3-paraview libopenmpi-dev openmpi-bin ccache)
mpi_packages=(libopenmpi-dev openmpi-bin)

# install_missing PACKAGE...: apt-get install the ones not installed yet.
install_missing() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "shockdem: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Compiler launcher: ccache where installed (paths taken relative to the repository, so build/ and build-mpi/ share
# their identical objects).
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=true
fi

build_release() {
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
  cmake --build "$build" -j "$jobs"
}

# The MPI build (docs/mpi.md) in build-mpi/: the program and, with "tests", the MPI tests only.
mpi_build="${SHOCKDEM_MPI_BUILD_DIR:-$repo/build-mpi}"
build_mpi() {
  cmake -S "$repo" -B "$mpi_build" -DCMAKE_BUILD_TYPE=Release -DSHOCKDEM_MPI=ON "${launcher[@]}" >/dev/null
  if [ "${1:-}" = tests ]; then
    cmake --build "$mpi_build" -j "$jobs" --target shockdem test_cli_mpi
  else
    cmake --build "$mpi_build" -j "$jobs" --target shockdem
  fi
}

cmd=${1:-run}
[ $# -gt 0 ] && shift
case "$cmd" in
  run)
    install_missing "${packages[@]}"
    build_release
    exec "$build/shockdem" verify "$@"
    ;;
  test)
    install_missing "${packages[@]}" "${test_packages[@]}"
    build_release
    # The default run excludes studies labelled `long` (run them with: ctest --test-dir build -L long).
    ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE long "$@"
    # Then the MPI build's own tests under mpirun (sweeps over 2 and 4 ranks: tests/cli/test_cli_mpi.cpp).
    build_mpi tests
    exec ctest --test-dir "$mpi_build" --output-on-failure -j "$jobs" -L mpi "$@"
    ;;
  mpi)
    install_missing "${packages[@]}" "${mpi_packages[@]}"
    build_mpi
    echo "MPI build: $mpi_build/shockdem (mpirun -n N $mpi_build/shockdem hugoniot ...; docs/mpi.md)"
    ;;
  build)
    install_missing "${packages[@]}"
    build_release
    ;;
  sanitize)
    # AddressSanitizer (out-of-bounds, use-after-free, leaks) and UndefinedBehaviorSanitizer (overflow, bad
    # casts, misaligned access) over the whole suite; any report fails the test that triggered it.
    install_missing "${packages[@]}" "${test_packages[@]}"
    san=${SHOCKDEM_SAN_BUILD_DIR:-$repo/build-san}
    flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
    cmake -S "$repo" -B "$san" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
    cmake --build "$san" -j "$jobs"
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    # The ParaView check runs pvpython, not shockdem code; the reference table is Python. Both are left out.
    exec ctest --test-dir "$san" --output-on-failure -j "$jobs" -LE "long|paraview|reference" --timeout 1500 "$@"
    ;;
  *)
    echo "usage: bash scripts/dev.sh run|test|build|sanitize [options]" >&2
    exit 2
    ;;
esac
