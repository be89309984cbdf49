#!/usr/bin/env bash
# shockdem set-up and entry point for a fresh Debian 12 machine (run as root, or with sudo available).
#
#   bash scripts/dev.sh run [shockdem verify options]   install what is missing, build (Release), run `shockdem verify`
#   bash scripts/dev.sh test [ctest options]            install what is missing, build (Release), run the test suite
#   bash scripts/dev.sh build                           install what is missing and build only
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
# libopenmpi-dev and openmpi-bin: sweeps over MPI ranks (docs/mpi.md; mpirun runs the tests labelled mpi).
packages=(
  build-essential cmake pkg-config
  libsundials-dev libeigen3-dev libgsl-dev libhdf5-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev catch2 libcereal-dev
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy python3-h5py
)
test_packages=(python3-mpmath hdf5-tools paraview python3-paraview)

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

build_release() {
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j "$jobs"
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
    exec ctest --test-dir "$build" --output-on-failure -j "$jobs" -LE long "$@"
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
