#!/usr/bin/env bash
# The LIO on a rig whose IMU has offsets at power-on, as every real MEMS IMU has (the BMI088's
# data sheet gives ±1 °/s and ±20 mg as typical): its second start (LioConfig::
# secondStartAfterSeconds) maps closer than one start, and the offsets it reports in
# lio_stats.json (imu_bias) are the simulated ones, so that a field engineer can read there
# what the rig's IMU has.
# Usage: lio_imu_bias.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
failures=0 pass=0
check() { if "${@:2}"; then pass=$((pass + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi; }
rm -rf "$work" && mkdir -p "$work"

# hw/rigs/sim_lidar_imu.yaml with the Avia's built-in IMU offset (in its frame; gyro in °/s,
# accelerometer in mg): about the data sheet's typical size, on every axis.
gyro=(0.6 -0.8 1.0) accel=(-14 18 12)
sed "s|^\( *\)time_sync: none.*|&\n\1imu_gyro_bias_deg_s: [${gyro[0]}, ${gyro[1]}, ${gyro[2]}]\n\1imu_accel_bias_mg: [${accel[0]}, ${accel[1]}, ${accel[2]}]|" \
    "$src/hw/rigs/sim_lidar_imu.yaml" >"$work/biased.yaml"
check "the rig file takes the offsets" test "$(grep -c '^ *imu_[a-z]*_bias_' "$work/biased.yaml")" -eq 2

# 30 s of the room's walk: the offsets across the vertical show once the rig has turned.
"$livgm" sim world --scene room --rig "$work/biased.yaml" --trajectory handheld_walk --duration 30s \
    --seed 43 --out "$work/room" >"$work/session" 2>"$work/gen.err"
session=$(cat "$work/session")
ate_of() {
    "$livgm" eval traj --gt "$session/gt/trajectory.tum" --est "$1/trajectory.tum" --json |
        node -e 'console.log(JSON.parse(require("fs").readFileSync(0)).ate_rmse_m)'
}
second_start_of() { node -e 'console.log(require(process.argv[1]).second_start !== null)' "$1/lio_stats.json"; }
# One start only: the map of the first seconds is built while the filter learns the offset.
"$livgm" lio "$session" --out "$work/one" --second-start-after 0 >/dev/null 2>"$work/one.err"
check "livgm lio --second-start-after 0 exits 0 ($(tail -1 "$work/one.err"))" test $? -eq 0
"$livgm" lio "$session" >/dev/null 2>"$work/lio.err"
check "livgm lio exits 0 ($(tail -1 "$work/lio.err"))" test $? -eq 0
one=$(ate_of "$work/one") ate=$(ate_of "$session/map")
echo "ATE RMSE $ate m; with one start $one m"
check "one start is one start ($(second_start_of "$work/one"))" test "$(second_start_of "$work/one")" = false
check "the second start was made ($(second_start_of "$session/map"))" test "$(second_start_of "$session/map")" = true
# This walk mapped 0.95 cm off without the offsets, 3.4 cm with them and one start, 1.3 cm with
# the second start (2026-12-25).
check "ATE RMSE $ate m is at most 0.02 m" node -e "process.exit(Number('$ate') <= 0.02 ? 0 : 1)"
check "the second start maps closer than one ($ate against $one m)" node -e "process.exit(Number('$ate') < Number('$one') ? 0 : 1)"

# Reported against simulated, per axis. The gyro's offset is what the still start averages
# (less its white noise: 0.014 °/s/√Hz over 0.5 s); the accelerometer's along the vertical is
# what the still rig's reading exceeds gravity by, across it what the turns give the filter.
report=$(node -e '
    const b = require(process.argv[1]).summary.imu_bias;
    const want = { gyro_deg_s: process.argv[2].split(",").map(Number), accel_mg: process.argv[3].split(",").map(Number) };
    const limit = { gyro_deg_s: 0.05, accel_mg: 4 };
    let bad = 0;
    for (const k of ["gyro_deg_s", "accel_mg"]) {
        const got = b[k].map((v) => v.toFixed(3));
        const off = b[k].map((v, i) => Math.abs(v - want[k][i]));
        if (Math.max(...off) > limit[k]) bad++;
        console.log(`${k}: reported [${got}] for [${want[k]}], worst ${Math.max(...off).toFixed(3)} off (limit ${limit[k]})`);
    }
    process.exit(bad)' "$session/map/lio_stats.json" "$(IFS=,; echo "${gyro[*]}")" "$(IFS=,; echo "${accel[*]}")")
rc=$?
echo "$report"
check "the reported offsets are the simulated ones" test $rc -eq 0
echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
