#!/usr/bin/env bash
# Generates the 60 s synthetic sessions the LIO tests use (handheld walk; Avia and its IMU only:
# hw/rigs/sim_lidar_imu.yaml): room, courtyard and corridor, each with a seed of its own.
# Writes WORKDIR/<scene>.session holding the session folder.
# Usage: lio_sessions.sh LIVGM SOURCE_DIR WORKDIR
set -euo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
seed=31
for scene in room courtyard corridor; do
    "$livgm" sim world --scene "$scene" --rig "$src/hw/rigs/sim_lidar_imu.yaml" --trajectory handheld_walk \
        --duration 60s --seed $seed --out "$work/$scene" 2>/dev/null >"$work/$scene.session"
    echo "$scene: seed $seed: $(cat "$work/$scene.session")"
    seed=$((seed + 1))
done
