#!/usr/bin/env bash
# The simulated MV-CA013 checked by a GigE Vision client nobody here wrote (issue 13, point 7):
# `livgm sim camera` serves the camera of hw/rigs/sim.yaml (640x512 BayerRG8: rendering the
# 1280x1024 default keeps 10 Hz only with both cores to itself, which ctest -j2 does not leave
# it); Aravis's arv-camera-test-0.8 streams it at 10 Hz.
# Usage: sim_camera_cli.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/check_lib.sh"
"$livgm" sim camera --rig "$src/hw/rigs/sim.yaml" --duration 7s --serial CLITEST >"$work/sim.out" 2>"$work/sim.err" &
sim=$!
sleep 2
arv-camera-test-0.8 -n 127.0.0.1 -w 640 -h 512 -f 10 --features "PixelFormat=BayerRG8" \
    --duration=3 >"$work/client.out" 2>&1
check "arv-camera-test-0.8 exits 0" test $? -eq 0
wait $sim
check "livgm sim camera exits 0" test $? -eq 0
value() { awk -v k="$1" '$1 == k { print $3 }' "$work/client.out"; }
completed=$(value n_completed_buffers) failures=$(value n_failures)
rendered=$(awk '/ frames: / { print $NF }' "$work/sim.err")
echo "arv-camera-test: $completed frames completed, $failures failed; the simulator rendered $rendered"
check "about 30 frames in 3 s at 10 Hz ($completed)" holds "${completed:-0} >= 25 && ${completed:-0} <= 32"
check "no failed frame ($failures)" test "${failures:-1}" = 0
check "every frame was the world, none grey ($(grep -c grey "$work/sim.err") warnings)" test "$(grep -c grey "$work/sim.err")" = 0
finish
