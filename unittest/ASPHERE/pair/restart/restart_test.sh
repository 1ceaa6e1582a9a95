#!/bin/bash
# write_restart during a run, read_restart in a new process, continue, and compare the
# final state with the uninterrupted run: usage restart_test.sh <lmp> <input dir> <eta> <xgt> <tol>
# [<redefine> [<rolling> [<twisting>]]]: continue with a new pair_style command (this keyword,
# or none) after read_restart; rolling and twisting sub-models with their coefficients, e.g.
# "sds 500.0 0.0 0.3" (default none)
# Without damping (eta = xgt = 0) the forces at the restart step depend only on positions
# and the stored contact history, so the continuation is exact (round-off); with damping
# the restarted run's first forces see v(t) instead of v(t - dt/2) (velocity Verlet). The same
# holds for rolling and twisting without their damping: their histories advance with the
# half-step velocities, the same in both runs.
set -e
lmp=$1 dir=$2 eta=$3 xgt=$4 tol=$5 redefine=${6:-none} rolling=${7:-none} twisting=${8:-none}
name=gse-restart-$eta-$redefine-${rolling%% *}-${twisting%% *}
"$lmp" -log none -echo none -screen none -in "$dir/in.restart-full" -var name "$name" -var eta "$eta" -var xgt "$xgt" \
  -var rolling "$rolling" -var twisting "$twisting"
"$lmp" -log none -echo none -screen none -in "$dir/in.restart-continue" -var name "$name" \
  -var eta "$eta" -var xgt "$xgt" -var redefine "$redefine" -var rolling "$rolling" \
  -var twisting "$twisting"
status=0
awk -v tol="$tol" '
  FNR == 1 { file++ }
  /^ITEM: ATOMS/ { atoms[file] = 1; next }
  atoms[file] && file == 1 { for (k = 2; k <= NF; k++) ref[$1, k] = $k; n++ }
  atoms[file] && file == 2 { for (k = 2; k <= NF; k++) { d = $k - ref[$1, k]; if (d < 0) d = -d; if (d > max) max = d }; m++ }
  END {
    printf "atoms %d %d, max difference %.3g (tolerance %g)\n", n, m, max, tol
    exit !(n == m && n > 0 && max <= tol)
  }' "$name-full.dump" "$name-continued.dump" || status=$?
rm -f "$name".*.restart "$name-full.dump" "$name-continued.dump"
exit $status
