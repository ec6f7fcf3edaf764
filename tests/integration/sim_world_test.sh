#!/usr/bin/env bash
# livgm sim world as a user runs it: a session with the files of a real recording and its
# ground truth, byte-identical for the same seed, different for another; and clear errors.
# Usage: sim_world_test.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 pass=0
check() { if "${@:2}"; then pass=$((pass + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi; }

run() { "$livgm" sim world --scene box_room --rig "$src/hw/rigs/sim.yaml" --duration 2s --seed "$1" --out "$work/$2" 2>"$work/$2.err"; }
a=$(run 7 a) b=$(run 7 b) c=$(run 8 c)
check "sim world prints the session folder" test -d "$a"
for f in rig.yaml session.json log_000.mcap gt/trajectory.tum gt/structure.ply gt/scene.yaml; do
    check "$f is written" test -s "$a/$f"
done
check "same seed, same log bytes" cmp -s "$a/log_000.mcap" "$b/log_000.mcap"
check "same seed, same ground truth" cmp -s "$a/gt/trajectory.tum" "$b/gt/trajectory.tum"
check "another seed, another log" bash -c "! cmp -s '$a/log_000.mcap' '$c/log_000.mcap'"
info=$("$livgm" log info "$a/log_000.mcap")
check "the log is complete" grep -q "health: complete" <<<"$info"
for topic in /livox/lidar /livox/imu /imu/data /camera/image_raw /camera/camera_info; do
    check "$topic is recorded" grep -qE "^$topic +[a-z_]+/msg/[A-Za-z0-9]+ +[1-9]" <<<"$info"
done
check "the Avia's IMU runs at 200 Hz" grep -qE "^/livox/imu +sensor_msgs/msg/Imu +400 +200.00" <<<"$info"
check "the trajectory has a pose per 5 ms" test "$(grep -vc '^#' "$a/gt/trajectory.tum")" -eq 400
# structure.ply: at least one point per cm² of the 8 x 6 x 3 m room's 180 m² of walls, floor, ceiling.
points=$(grep -a -m1 '^element vertex' "$a/gt/structure.ply" | awk '{print $3}')
check "structure.ply has >= 1 point per cm² ($points)" test "$points" -ge 1800000
if command -v node >/dev/null; then
    check "the log reads in the third-party readers" node "$src/tests/interop/check_mcap.mjs" "$a/log_000.mcap" >/dev/null
fi
# The session in open formats.
"$livgm" sim export "$a" --out "$work/export" 2>"$work/export.err"
check "export exits 0" test $? -eq 0
check "one .bin per scan" test "$(ls "$work/export/lidar" | wc -l)" -eq 20
check "scan files hold 5 floats per point" bash -c "(( \$(stat -c %s '$work/export/lidar/$(ls "$work/export/lidar" | head -1)') % 20 == 0 ))"
check "imu.csv has a line per sample and a header" test "$(wc -l <"$work/export/imu.csv")" -eq 401
check "a PNG per image" test "$(ls "$work/export/camera" | grep -c '\.png$')" -eq 20
check "PNG files are PNG" bash -c "head -c 8 '$work/export/camera/$(ls "$work/export/camera" | grep png | head -1)' | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
check "a camera pose per image" test "$(grep -vc '^#' "$work/export/camera/poses.tum")" -eq 20
check "the export explains itself" grep -q "float32" "$work/export/README.md"
out=$("$livgm" sim export "$work/nowhere" --out "$work/x" 2>&1); rc=$?
check "export of a missing session is exit 2" bash -c "[[ $rc -eq 2 ]] && grep -q 'pass a session folder' <<<'$out'"
out=$("$livgm" sim world --scene atlantis --rig "$src/hw/rigs/sim.yaml" --out "$work/x" 2>&1); rc=$?
check "an unknown scene is exit 2 and lists the scenes" bash -c "[[ $rc -eq 2 ]] && grep -q 'the scenes are: box_room, corridor, courtyard, room, street' <<<'$out'"
out=$("$livgm" sim world --scene room --rig "$src/hw/rigs/avia.yaml" --out "$work/x" 2>&1); rc=$?
check "a real device cannot be simulated offline" bash -c "[[ $rc -eq 2 ]] && grep -q 'is a real device' <<<'$out'"
echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
