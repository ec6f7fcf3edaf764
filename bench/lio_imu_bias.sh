#!/usr/bin/env bash
# The LIO on IMUs with offsets at power-on, as real MEMS IMUs have, over many seeds: the walks
# of bench/lio_seeds.sh generated once with the Avia's built-in IMU exact but for its white
# noise (plain) and once with turn-on offsets (biased), the biased ones mapped with the LIO's
# second start (the default) and with one start only (--second-start-after 0).
# Usage: bench/lio_imu_bias.sh BUILD_DIR OUT_DIR [FIRST_SEED [COUNT [SCENES...]]]
# GYRO_DEG_S and ACCEL_MG (three numbers each, comma-separated) set the offsets; by default
# about the BMI088's typical ones on every axis, those of tests/integration/lio_imu_bias.sh.
set -euo pipefail
build=$1 out=$2
shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
gyro=${GYRO_DEG_S:-0.6,-0.8,1.0} accel=${ACCEL_MG:--14,18,12}
mkdir -p "$out"
sed "s|^\( *\)time_sync: none.*|&\n\1imu_gyro_bias_deg_s: [$gyro]\n\1imu_accel_bias_mg: [$accel]|" \
    "$here/hw/rigs/sim_lidar_imu.yaml" >"$out/biased.yaml"
[[ $(grep -c '^ *imu_[a-z]*_bias_' "$out/biased.yaml") -eq 2 ]] || { echo "could not add the offsets to the rig file" >&2; exit 2; }

echo "plain (no offsets):"
"$here/bench/lio_seeds.sh" "$build" "$out/plain" "$@" || true
echo "biased (gyro [$gyro] deg/s, accelerometer [$accel] mg), second start:"
RIG=$out/biased.yaml "$here/bench/lio_seeds.sh" "$build" "$out/biased" "$@" || true
# The same sessions, hard-linked, with a map folder of their own.
rm -rf "$out/biased-one-start" && mkdir -p "$out/biased-one-start"
for walk in "$out/biased"/*/; do
    cp -al "$walk" "$out/biased-one-start/$(basename "$walk")"
    rm -rf "$out/biased-one-start/$(basename "$walk")"/*/map
done
echo "biased, one start:"
LIO_ARGS="--second-start-after 0" RIG=$out/biased.yaml \
    "$here/bench/lio_seeds.sh" "$build" "$out/biased-one-start" "$@" || true
