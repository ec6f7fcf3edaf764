#!/usr/bin/env bash
# livgm doctor (issue 16, point 7): the simulated rig is ready; a rig whose LiDAR and camera are
# real devices is ready while a simulated Avia (its own process, on loopback) and Aravis's fake
# GigE Vision camera answer, and not ready, with what to check, when they are gone; a storage
# too small for the wanted minutes fails; --json holds the same checks.
# Usage: doctor_test.sh LIVGM SOURCE_DIR WORK_DIR
set -uo pipefail
livgm=$1 src=$2 work=$3
source "$src/tests/integration/check_lib.sh"
rm -rf "$work" && mkdir -p "$work"
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null' EXIT

"$livgm" doctor --rig "$src/hw/rigs/sim.yaml" --out "$work" >"$work/sim.out" 2>&1
rc=$?
check "the simulated rig is ready (exit $rc)" test $rc -eq 0
check "its simulated devices are skipped, not probed" grep -q "^skip  lidar avia       simulated" "$work/sim.out"
check "the storage line gives minutes at the rig's data rate" grep -qE "^ok    storage .* minutes at the rig's [0-9.]+ MB/s" "$work/sim.out"

cat >"$work/rig.yaml" <<YAML
rig: doctor-test
lidars:
  - name: avia
    driver: livox
    broadcast_code: "SIMAVIA00000009"
    discovery_port: 56390
cameras:
  - name: camera
    driver: aravis
    width: 512
    height: 512
    rate_hz: 10
    intrinsics: [400, 400, 256, 256]
    aravis: {device: 127.0.0.1, trigger: free}
YAML
"$livgm" doctor --rig "$work/rig.yaml" --out "$work" --wait 1s >"$work/absent.out" 2>&1
rc=$?
check "without the devices the rig is not ready (exit $rc)" test $rc -eq 1
check "... and it says the LiDAR was not heard" grep -q "^FAIL  lidar avia       no broadcast from SIMAVIA00000009" "$work/absent.out"
check "... and the camera does not answer" grep -q "^FAIL  camera camera    no GigE Vision camera answers at 127.0.0.1" "$work/absent.out"

arv-fake-gv-camera-0.8 -i 127.0.0.1 >/dev/null 2>&1 & pids+=($!)
"$livgm" sim avia --ip 127.0.0.91 --discovery-port 56390 --broadcast-code SIMAVIA00000009 --duration 30s >"$work/avia.log" 2>&1 & pids+=($!)
for _ in $(seq 50); do grep -q broadcasting "$work/avia.log" && break; sleep 0.1; done
"$livgm" doctor --rig "$work/rig.yaml" --out "$work" --wait 2500ms >"$work/present.out" 2>&1
rc=$?
cat "$work/present.out"
check "with them it is ready (exit $rc)" test $rc -eq 0
check "... the LiDAR's broadcast heard from its address" grep -q "^ok    lidar avia       SIMAVIA00000009 heard from 127.0.0.91" "$work/present.out"
check "... the camera answering" grep -q "^ok    camera camera    Aravis Fake" "$work/present.out"

"$livgm" doctor --rig "$work/rig.yaml" --out "$work" --wait 2500ms --min-minutes 99999 --json >"$work/full.json" 2>&1
rc=$?
check "a disk that cannot hold the wanted minutes fails (exit $rc)" test $rc -eq 1
check "--json says so, check by check" \
    holds "$(json 'j.healthy === false && j.checks.find(c => c.check === "storage").level === "FAIL" && j.checks.find(c => c.check === "lidar avia").level === "ok"' <"$work/full.json")"
# The real L515 rig on a machine without the camera: each stream says what to check.
"$livgm" doctor --rig "$src/hw/rigs/l515.yaml" --out "$work" >"$work/l515.out" 2>&1
rc=$?
check "the L515 rig without an L515 is not ready (exit $rc)" test $rc -eq 1
check "... its depth stream says where it looked and what to run" \
    grep -q "^FAIL  camera l515_depth no L515 depth node under /sys/class/video4linux: .*lsusb -d 8086:0b64" "$work/l515.out"
"$livgm" doctor --rig "$work/missing.yaml" >/dev/null 2>&1
rc=$?
check "a missing rig file is bad input (exit $rc)" test $rc -eq 2
finish
