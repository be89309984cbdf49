#!/bin/sh
# ctest driver for scripts/check_xdmf.py: runs a small flyer deck, then opens its XDMF with ParaView's pvpython
# (headless) and compares every field at every time step with the HDF5 files. It FAILS, not skips, when pvpython
# or h5py is missing: a check that silently does not run tells a user nothing. scripts/dev.sh installs Debian's
# `paraview` and `python3-paraview` (both are needed for pvpython) and `python3-h5py`.
# Usage: check_xdmf_ctest.sh <shockdem binary> <source dir> <scratch dir>
set -u
bin=$1; src=$2; out=$3
if ! command -v pvpython >/dev/null 2>&1; then
    echo "FAILED: pvpython not found: install Debian's 'paraview' and 'python3-paraview' (bash scripts/dev.sh test does)"
    exit 1
fi
rm -rf "$out"
# 200 um flyer + 400 um target: 78 columns x 3 rows = 234 elements; snapshots at 0, 10, 20, 30 ns.
"$bin" run "$src/cases/flyer_alpha.toml" --out "$out" --quiet \
    --set geometry.flyer_length=200um --set geometry.target_length=400um \
    --set run.end_time=30ns --set run.snapshot_interval=10ns || exit 1
points=$(grep -o 'NumberOfElements="[0-9]*"' "$out/particles.xdmf" | head -1 | grep -o '[0-9]*')
# The point count is checked against the HDF5 files independently of the XDMF text: h5dump's dataspace.
if command -v h5dump >/dev/null 2>&1; then
    h5points=$(h5dump -H -d /particles/id "$out/particles_000000.h5" | grep -o 'DATASPACE  SIMPLE { ( [0-9]*' | grep -o '[0-9]*$')
    [ "$h5points" = "$points" ] || { echo "XDMF says $points points, HDF5 has $h5points"; exit 1; }
fi
exec pvpython --force-offscreen-rendering "$src/scripts/check_xdmf.py" "$out/particles.xdmf" "$points" 4
