#!/usr/bin/env bash
# How fast `livgm sim world` generates a session, as a ratio to real time (at least 1: a 60 s
# session in at most 60 s of wall time), for the simulated rig (Avia + IMU + a 640x512 camera
# at 10 Hz) and with a 1280x1024 camera.
# Usage: bench/sim_world_speed.sh [LIVGM] [DURATION_S] [SCENE]
set -euo pipefail
livgm=${1:-build/release/apps/livgm} duration=${2:-60} scene=${3:-room}
work=$(mktemp -d /tmp/livgm-simspeed.XXXXXX)
trap 'rm -rf "$work"' EXIT
sed -e 's/width: 640/width: 1280/; s/height: 512/height: 1024/' \
    -e 's/intrinsics: \[400.0, 400.0, 320.0, 256.0\]/intrinsics: [800.0, 800.0, 640.0, 512.0]/' hw/rigs/sim.yaml >"$work/sim_1280.yaml"
for rig in hw/rigs/sim.yaml "$work/sim_1280.yaml"; do
    size=$(grep -m1 -E '^ +width:' "$rig" | awk '{print $2}')x$(grep -m1 -E '^ +height:' "$rig" | awk '{print $2}')
    start=$(date +%s.%N)
    "$livgm" sim world --scene "$scene" --rig "$rig" --duration "${duration}s" --out "$work/out" >/dev/null 2>&1
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
    printf 'camera %-9s  %s s of data in %6.1f s wall: %5.2f x real time (%d cores)\n' \
        "$size" "$duration" "$wall" "$(awk -v d="$duration" -v w="$wall" 'BEGIN {print d / w}')" "$(nproc)"
    rm -rf "$work/out"
done
