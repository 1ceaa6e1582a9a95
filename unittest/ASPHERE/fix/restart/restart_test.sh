#!/bin/bash
# write_restart during a run, read_restart in a new process, redefine the fixes, continue, and
# compare the final state (and the contacts array) with the uninterrupted run: usage
# restart_test.sh <lmp> <input dir> <wall: plane or drum> <tol>. Without damping the forces at
# the restart step depend only on positions and the stored contact histories (of the pairs and
# of the wall contacts: the models' springs and the warm starts of curved faces), and the wall's
# motion continues from the restart file (the floor's wiggle phase, the drum's rotation), so the
# continuation is exact to round-off: the curved faces' ascents at the restarted run's setup start
# from the converged contact points of the restart step, projected onto the surface again
# (1e-16), which the pile's collisions amplify over the steps (1e-16 after 400 steps).
set -e
lmp=$1 dir=$2 wall=$3 tol=$4
name=wall-gse-restart-$wall
"$lmp" -log none -echo none -screen none -in "$dir/in.restart-full" -var name "$name" -var dir "$dir" -var wall "$wall"
"$lmp" -log none -echo none -screen none -in "$dir/in.restart-continue" -var name "$name" -var dir "$dir" -var wall "$wall"
status=0
# particles in contact with the wall at the restart step
touching=$(awk '/^ITEM: TIMESTEP/ { getline; step = $1; next } /^ITEM:/ { next } step == 1000 && $2 > 0 { n++ } END { print n + 0 }' "$name-contacts.dump")
awk -v touching="$touching"  -v tol="$tol" '
  FNR == 1 { file++ }
  /^ITEM: ATOMS/ { atoms[file] = 1; next }
  atoms[file] && file == 1 { for (k = 2; k <= NF; k++) ref[$1, k] = $k; n++ }
  atoms[file] && file == 2 { for (k = 2; k <= NF; k++) { d = $k - ref[$1, k]; if (d < 0) d = -d; if (d > max) max = d }; m++ }
  END {
    printf "atoms %d %d (%d touching the wall at the restart), max difference %.3g (tolerance %g)\n", n, m, touching, max, tol
    exit !(n == m && n > 0 && touching > 0 && max <= tol)
  }' "$name-full.dump" "$name-continued.dump" || status=$?
rm -f "$name".*.restart "$name-full.dump" "$name-continued.dump" "$name-contacts.dump"
exit $status
