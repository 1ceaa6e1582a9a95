#!/bin/bash
# Angle of repose of spheres versus rolling resistance: in.repose with n = 2 and rolling sds
# mu_roll = 0, 0.05, 0.1, 0.2, 0.4, two orientation seeds each, on 2 MPI ranks, in scratch
# directories sweep/roll<mu>-s<seed>; writes rolling_sweep.dat (mu_roll seed angle), prints
# the mean and spread per mu_roll and draws rolling.png (rolling_plot.py, matplotlib).
#   LMP=/path/to/lmp PYTHON=/usr/bin/python3 bash rolling_sweep.sh   (PYTHON: one with matplotlib)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${LMP:-$here/../../build/lmp}
mpirun=${MPIRUN:-mpirun -np 2}
out=$here/rolling_sweep.dat
echo "# mu_roll seed angle_of_repose_deg (in.repose, spheres n = 2, fit of both flanks)" > "$out"
for mu in 0.0 0.05 0.1 0.2 0.4; do
  for seed in 1000 2000; do
    dir=$here/sweep/roll$mu-s$seed
    mkdir -p "$dir"
    (cd "$dir" && $mpirun "$lmp" -in "$here/in.repose" -var n 2 -var mu_roll $mu -var seed $seed \
       -var images no -log log.repose > /dev/null)
    angle=$(python3 "$here/repose.py" "$dir/heap_profile.dat" | awk '/angle of repose/ {print $4}')
    echo "mu_roll = $mu seed $seed: angle of repose $angle deg"
    echo "$mu $seed $angle" >> "$out"
  done
done
awk '!/^#/ {s[$1]+=$3; q[$1]+=$3*$3; k[$1]++} END {for (m in s) {a=s[m]/k[m]; printf "mu_roll = %s: mean %.1f deg, spread %.1f deg over %d runs\n", m, a, sqrt((q[m]-k[m]*a*a)/(k[m]-1)), k[m]}}' "$out" | sort -t= -k2 -g
${PYTHON:-python3} "$here/rolling_plot.py" "$out" "$here/rolling.png"
