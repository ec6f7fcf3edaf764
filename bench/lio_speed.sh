#!/usr/bin/env bash
# LIO speed and memory (issue 6, point 6): a long synthetic session (default 10 minutes of the
# Avia and its IMU walking up and down the 200 m street, which leaves the 60 m local map behind),
# `livgm lio` pinned to one core. Reports the mean and p99 time per 100 ms scan, as ratios to the
# scan period (real time) and to the 20 ms target, resident memory every 100 scans (flat once
# the local map is full) and the ATE against the ground truth.
# Usage: bench/lio_speed.sh BUILD_DIR OUT_DIR [SECONDS [SCENE]]
set -euo pipefail
build=$1 out=$2 seconds=${3:-600} scene=${4:-street}
here=$(cd "$(dirname "$0")/.." && pwd)
livgm=$build/apps/livgm
rm -rf "$out" && mkdir -p "$out"
session=$("$livgm" sim world --scene "$scene" --rig "$here/hw/rigs/sim_lidar_imu.yaml" --structure-spacing 0.2 \
    --trajectory handheld_walk --duration "${seconds}s" --seed 99 --out "$out" 2>/dev/null)
echo "session: $session ($(du -sh "$session" | cut -f1))"
/usr/bin/time -f "%e s wall, %M KB peak resident" taskset -c 0 "$livgm" lio "$session" >/dev/null 2>"$out/lio.err" || { cat "$out/lio.err"; exit 1; }
tail -1 "$out/lio.err"
node - "$session/map/lio_stats.json" <<'JS'
const j = require(process.argv[2]);
const s = j.summary;
console.log(`scans ${s.scans}: mean ${s.mean_ms.toFixed(2)} ms, p99 ${s.p99_ms.toFixed(2)} ms per scan`);
console.log(`  real time (100 ms per scan): ${(100 / s.mean_ms).toFixed(1)}x; target 20 ms mean: ${(20 / s.mean_ms).toFixed(1)}x under; target 50 ms p99: ${(50 / s.p99_ms).toFixed(1)}x under`);
console.log("resident memory by session time:");
const m = j.memory;
for (let i = 0; i < m.length; i += Math.max(1, Math.floor(m.length / 12))) {
  console.log(`  ${m[i].session_s.toFixed(0).padStart(5)} s  ${m[i].resident_mb.toFixed(1)} MB  ${m[i].map_roots} voxels`);
}
const last = m[m.length - 1];
console.log(`  ${last.session_s.toFixed(0).padStart(5)} s  ${last.resident_mb.toFixed(1)} MB  ${last.map_roots} voxels (last)`);
JS
"$livgm" eval traj --gt "$session/gt/trajectory.tum" --est "$session/map/trajectory.tum"
