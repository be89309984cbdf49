#!/bin/sh
# ctest `reference:table_fresh`: regenerates the independent reference table and fails if the committed one
# (verification/reference/reference_table.csv, which `shockdem verify` reads) differs from what the script makes.
# Exits 77 (ctest SKIP_RETURN_CODE) with a message when python3-mpmath is missing; scripts/dev.sh installs it.
# Usage: check_fresh.sh <source dir> <scratch file>
set -u
src=$1; out=$2
committed="$src/verification/reference/reference_table.csv"
if ! python3 -c "import mpmath" >/dev/null 2>&1; then
    echo "SKIPPED: python3 cannot import mpmath (install Debian's python3-mpmath; scripts/dev.sh does)"
    exit 77
fi
python3 "$src/verification/reference/make_reference_table.py" "$out" || { echo "make_reference_table.py failed"; exit 1; }
if diff -u "$committed" "$out" > "$out.diff"; then
    echo "$committed: reproduced ($(grep -vc '^#' "$committed") rows)"
    exit 0
fi
head -40 "$out.diff"
echo "STALE: $committed differs from what verification/reference/make_reference_table.py gives; regenerate it with"
echo "  python3 verification/reference/make_reference_table.py verification/reference/reference_table.csv"
exit 1
