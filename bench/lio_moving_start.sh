#!/usr/bin/env bash
# The moving-start test (tests/integration/lio_moving_start.sh) over several seeds of its draw
# of start times: 30 starts a seed (room, corridor, courtyard). Prints every run and, at the
# end, the runs over the 10 cm bar.
# Usage: bench/lio_moving_start.sh BUILD WORKDIR [SEEDS...]   (default seeds 1-9)
set -uo pipefail
build=$1 work=$2
shift 2
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(1 2 3 4 5 6 7 8 9)
src=$(cd "$(dirname "$0")/.." && pwd)
log=$(mktemp)
for seed in "${seeds[@]}"; do
    "$src/tests/integration/lio_moving_start.sh" "$build" "$work" "$seed" | tee -a "$log"
done
echo "seeds ${seeds[*]}: $(grep -c 'LIO joined' "$log") runs, over 10 cm: $(grep -c '^FAIL' "$log")"
grep '^FAIL' "$log"
rm -f "$log"
