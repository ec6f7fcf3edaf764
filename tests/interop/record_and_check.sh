#!/usr/bin/env bash
# Records a short session of the simulated rig with one chunk compression and has the
# third-party MCAP and ROS 2 readers check the log (check_mcap.mjs).
# Usage: record_and_check.sh LIVGM RIG COMPRESSION WORKDIR
set -euo pipefail
livgm=$1 rig=$2 compression=$3 work=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
log=$("$livgm" record --rig "$rig" --duration 4s --out "$work" --compression "$compression")
"$livgm" log info "$log"
node "$here/check_mcap.mjs" "$log" --expect-topics /livox/lidar,/livox/scan_info,/livox/imu,/livox/status,/imu/data,/camera/image_raw,/camera/camera_info \
    --expect-metadata rig,calibration,software
