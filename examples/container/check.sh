#!/bin/bash
# The container check: 2000 mixed grains in a cylinder on a floor for 1e5 steps (in.container);
# PASS if none escaped and the floor's load plus the side wall's equals the weight within 0.1%.
#   LMP=/path/to/lmp MPIRUN="mpirun -np 2" bash check.sh [lammps -var arguments]
# Runs in the current directory (log.container, container.png); exit status 0 on PASS.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${LMP:-$here/../../build/lmp}
${MPIRUN:-} "$lmp" -in "$here/in.container" -log log.container "$@" > /dev/null
grep -E '^(container:|escaped:|loads|force balance error:|verdict:)' log.container
grep -q '^verdict: PASS' log.container
