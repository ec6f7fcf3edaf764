#!/usr/bin/env bash
# The LIO started on a rig in motion (issue 11, point 2): on the 60 s handheld walks of
# lio_sessions.sh (room, corridor, courtyard; made here the same way unless WORKDIR holds them)
# the LIO joins the log at 10 moments drawn by a seeded random draw (livgm lio --from), without
# the still start; every run must end with an ATE under 10 cm. Prints each start time, whether
# the LIO saw a still moment, the ATE, and the runs over the bar. The test command runs seed 2
# (the draw that had a 54 cm run before the start learnt to wait out a blank wall);
# bench/lio_moving_start.sh runs more seeds.
# Usage: lio_moving_start.sh BUILD WORKDIR [SEED | sweep]
set -uo pipefail
livgm=$1/apps/livgm work=$2 seed=${3:-1}
src=$(cd "$(dirname "$0")/../.." && pwd)
source "$src/tests/integration/check_lib.sh"
mkdir -p "$work/moving"
walk_seed=31  # the seeds of lio_sessions.sh: room 31, courtyard 32, corridor 33
for scene in room courtyard corridor; do
    [[ -f $work/$scene.session ]] || "$livgm" sim world --scene "$scene" --rig "$src/hw/rigs/sim_lidar_imu.yaml" \
        --trajectory handheld_walk --duration 60s --seed $walk_seed --out "$work/$scene" 2>/dev/null | tail -1 >"$work/$scene.session"
    walk_seed=$((walk_seed + 1))
done
# Ten start times in [3, 48] s, from a 31-bit LCG seeded with SEED (reproducible anywhere);
# SEED "sweep": every 0.5 s from 3 to 48 s.
if [[ $seed == sweep ]]; then
    starts=$(seq 3 0.5 48)
else
    starts=$(node -e '
  let x = Number(process.argv[1]) >>> 0; const out = [];
  for (let i = 0; i < 10; ++i) { x = (1103515245 * x + 12345) % 2147483648; out.push((3 + 45 * x / 2147483648).toFixed(2)); }
  console.log(out.join(" "));' "$seed")
fi
echo "start times (seed $seed): $starts"
for scene in room corridor courtyard; do
    session=$(cat "$work/$scene.session")
    t0=$(awk '/^[0-9]/ {print $1; exit}' "$session/gt/trajectory.tum")  # the session's start
    worst=0
    for t in $starts; do
        out="$work/moving/$scene-$t"
        "$livgm" lio "$session" --from "${t}s" --out "$out" >/dev/null 2>"$out.err"
        rc=$?
        ate=$("$livgm" eval traj --gt "$session/gt/trajectory.tum" --est "$out/trajectory.tum" --json 2>/dev/null | json 'j.ate_rmse_m')
        # The first pose: a start waits while its scans leave a direction open.
        read -r moving retries first < <(json "[j.warnings.moving_start, j.warnings.start_retries,
            (j.scans[0].stamp_ns / 1e9 - $t0).toFixed(2)].join(' ')" <"$out/lio_stats.json" 2>/dev/null)
        echo "$scene: LIO joined at $t s (moving start: $moving), first pose at ${first:-none} s after ${retries:-?} retries: ATE ${ate:-none} m"
        check "$scene from $t s: livgm lio exits 0 and ends with an ATE under 10 cm (${ate:-none} m)" \
            holds "$rc === 0 && ${ate:-1e9} < 0.10"
        worst=$(node -e "console.log(Math.max($worst, ${ate:-1e9}))")
    done
    echo "$scene: worst ATE $worst m over these starts"
done
finish
