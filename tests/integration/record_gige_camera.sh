#!/usr/bin/env bash
# The camera on the real camera path (issue 13): `livgm record` on hw/rigs/sim_gige_camera.yaml
# with Aravis's fake GigE Vision camera on 127.0.0.1 as the peer. The fake is killed in the
# middle of the recording and started again: the driver finds the camera lost within 2 s,
# reconnects, and the LiDAR and IMUs never stop recording; `livgm log info` shows the gap.
# Usage: record_gige_camera.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"
fake() { arv-fake-gv-camera-0.8 -i 127.0.0.1 -s GIGETEST >/dev/null 2>&1 & echo $!; }
trap 'kill $fake_pid 2>/dev/null' EXIT

fake_pid=$(fake)
sleep 1
"$livgm" record --rig "$src/hw/rigs/sim_gige_camera.yaml" --duration 12s --out "$work/rec" >/dev/null 2>"$work/rec.err" &
record_pid=$!
sleep 5
kill -9 "$fake_pid"
sleep 3
fake_pid=$(fake)
wait $record_pid
rc=$?  # taken before the message's $(...) would reset it
check "record exits 0 ($(tail -1 "$work/rec.err"))" test $rc -eq 0
grep -q "camera lost: no frame for 2.0 s" "$work/rec.err"
check "the driver said the camera was lost" test $? -eq 0
session=$(ls -d "$work"/rec/*/ | head -1)
"$livgm" log info "$session/log_000.mcap" --json >"$work/info.json"
"$livgm" log info "$session/log_000.mcap" >"$work/info.txt"
topic() { json "(j.topics.find(t => t.topic === '$1') || {})[process.argv[1] || 'messages']" <"$work/info.json"; }
frames=$(topic /camera/image_raw)
echo "camera frames: $frames"
# 12 s at 10 Hz, less the 2-3 s before the camera came up at start and the ~4 s it was away.
check "camera frames before and after the outage ($frames)" holds "$frames >= 40 && $frames <= 110"
camera_gap=$(json 'j.topics.find(t => t.topic === "/camera/image_raw").largest_gap_ns / 1e9' <"$work/info.json")
lidar_gap=$(json 'j.topics.find(t => t.topic === "/livox/lidar").largest_gap_ns / 1e9' <"$work/info.json")
imu_gap=$(json 'j.topics.find(t => t.topic === "/imu/data").largest_gap_ns / 1e9' <"$work/info.json")
echo "largest gaps: camera $camera_gap s, LiDAR $lidar_gap s, IMU $imu_gap s"
check "the camera's outage is a gap of 3-6 s ($camera_gap s)" holds "$camera_gap >= 3 && $camera_gap <= 6"
check "the LiDAR never stopped ($lidar_gap s)" holds "$lidar_gap < 0.25"
check "the IMU never stopped ($imu_gap s)" holds "$imu_gap < 0.05"
reconnects=$(json 'j.devices.find(d => d.kind === "camera").reconnects' <"$work/info.json")
check "the camera reconnected once ($reconnects)" test "$reconnects" = 1
grep -q "CAMERA LOST: no frame for 2.0 s" "$work/info.txt"
check "log info shows the loss" test $? -eq 0
grep -A8 "^camera " "$work/info.txt"
finish
