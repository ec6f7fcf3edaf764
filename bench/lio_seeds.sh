#!/usr/bin/env bash
# LIO accuracy over many seeds (issue 6, point 5: the limits must hold for any seed, not only
# the test's). Generates 60 s handheld walks (Avia and its IMU) for each scene and seed, runs
# `livgm lio` on each and reports the ATE RMSE per session, the worst per scene and how many
# exceed the issue's limits (room and courtyard 5 cm, corridor 30 cm). Sessions already in
# OUT_DIR are reused, so a change to the LIO is re-evaluated without regenerating them.
# Usage: [RIG=FILE] [LIO_ARGS=...] bench/lio_seeds.sh BUILD_DIR OUT_DIR [FIRST_SEED [COUNT [SCENES...]]]
# RIG: the rig file to generate with (hw/rigs/sim_lidar_imu.yaml by default), e.g. one whose
# IMU has a turn-on bias; LIO_ARGS: options for each `livgm lio` (bench/lio_imu_bias.sh).
set -euo pipefail
build=$1 out=$2 first=${3:-1} count=${4:-8}
shift $(($# < 4 ? $# : 4))
scenes=("$@")
[[ ${#scenes[@]} -eq 0 ]] && scenes=(room courtyard corridor)
here=$(cd "$(dirname "$0")/.." && pwd)
rig=${RIG:-$here/hw/rigs/sim_lidar_imu.yaml}
livgm=$build/apps/livgm
jobs=$(nproc)
mkdir -p "$out"

session_of() { ls -d "$out/$1-$2"/*/ 2>/dev/null | head -1; }

# Generate what is missing, one session per core.
for scene in "${scenes[@]}"; do
    for ((seed = first; seed < first + count; ++seed)); do
        [[ -n $(session_of "$scene" "$seed") ]] && continue
        while (($(jobs -r | wc -l) >= jobs)); do wait -n; done
        "$livgm" sim world --scene "$scene" --rig "$rig" \
            --trajectory handheld_walk --duration 60s --seed "$seed" --out "$out/$scene-$seed" \
            >/dev/null 2>"$out/$scene-$seed.gen.err" &
    done
done
wait

evaluate() {
    local scene=$1 seed=$2 session
    session=$(session_of "$scene" "$seed")
    # shellcheck disable=SC2086 # LIO_ARGS is a list of options
    "$livgm" lio "$session" ${LIO_ARGS:-} >/dev/null 2>"$out/$scene-$seed.lio.err" || { echo "$scene $seed lio-failed"; return; }
    "$livgm" eval traj --gt "$session/gt/trajectory.tum" --est "$session/map/trajectory.tum" --json |
        node -e 'const j=JSON.parse(require("fs").readFileSync(0));
                 const s=require(process.argv[3]).summary;
                 console.log(process.argv[1], process.argv[2], j.ate_rmse_m, s.degenerate_scans)' \
            "$scene" "$seed" "$session/map/lio_stats.json"
}
for scene in "${scenes[@]}"; do
    for ((seed = first; seed < first + count; ++seed)); do
        while (($(jobs -r | wc -l) >= jobs)); do wait -n; done
        evaluate "$scene" "$seed" >"$out/$scene-$seed.result" &
    done
done
wait

# Only this run's results: OUT_DIR may hold results of other seeds from another build.
results=()
for scene in "${scenes[@]}"; do
    for ((seed = first; seed < first + count; ++seed)); do results+=("$out/$scene-$seed.result"); done
done
cat "${results[@]}" | node -e '
const limit = { room: 0.05, courtyard: 0.05, corridor: 0.30 };
const rows = require("fs").readFileSync(0, "utf8").trim().split("\n").map((l) => l.split(" "));
const scenes = [...new Set(rows.map((r) => r[0]))];
let over = 0;
for (const scene of scenes) {
  const mine = rows.filter((r) => r[0] === scene).sort((a, b) => a[1] - b[1]);
  const ate = mine.map((r) => Number(r[2]));
  const bad = mine.filter((r) => !(Number(r[2]) <= (limit[scene] ?? 0.05)));
  over += bad.length;
  console.log(`${scene}: ${mine.length} seeds, ATE RMSE cm: ` +
              mine.map((r) => `${r[1]}:${(100 * r[2]).toFixed(1)}`).join(" "));
  console.log(`  worst ${(100 * Math.max(...ate)).toFixed(1)} cm, mean ${(100 * ate.reduce((a, b) => a + b, 0) / ate.length).toFixed(1)} cm, ` +
              `${bad.length} over the ${100 * (limit[scene] ?? 0.05)} cm limit; degenerate scans ` +
              mine.map((r) => r[3]).join(" "));
}
process.exit(over === 0 ? 0 : 1);'
