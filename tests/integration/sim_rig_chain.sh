#!/usr/bin/env bash
# The chain a user runs on the simulated rig (issue 11, points 1 and 3). Record hw/rigs/sim.yaml
# with the live LIO; the session has gt/, the walk waited for the devices and then stood still
# for world.still_s; its LiDAR points and IMU samples agree with the world at their stamps
# (check_recording_truth.py); `livgm lio` maps the recording, and the live LIO gave the same
# trajectory. Then replay the recording: re-recorded it is the same log (compared by the
# npm MCAP reader), the live LIO on the replay gives the offline trajectory, and --from,
# --topics, --duration and the recorded timing hold.
# Usage: sim_rig_chain.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"
source "$src/tests/integration/generated_walk.sh"

# The shipped rig with a longer still phase, to see that the key is honoured.
still=2
sed "s/^  still_s: [0-9.]*/  still_s: $still/" "$src/hw/rigs/sim.yaml" >"$work/sim.yaml"
check "the rig file stands still for ${still} s" grep -q "^  still_s: $still " "$work/sim.yaml"
duration=20

"$livgm" record --rig "$work/sim.yaml" --duration ${duration}s --out "$work/rec" --lio >/dev/null 2>"$work/rec.err"
rc=$?
check "record exits 0 ($(tail -1 "$work/rec.err"))" test $rc -eq 0
session=$(ls -d "$work"/rec/*/ | head -1)
for f in trajectory.tum structure.ply scene.yaml; do
    check "the recording has gt/$f" test -s "$session/gt/$f"
done
poses=$(grep -vc '^#' "$session/gt/trajectory.tum")
check "gt/trajectory.tum covers the recording ($poses poses at 5 ms)" test "$poses" -ge $((duration * 190))

# What the devices sent agrees with the world they were recorded in: each LiDAR point, placed by
# the true pose at its own stamp, on the true surfaces (best at its stamp, not 5 ms off), and the
# IMU's rotation rate the true one (best at its stamp, not 2 ms off).
node "$src/tests/interop/sensor_samples.mjs" "$session/log_000.mcap" "$work/points.txt" "$work/imu.txt" 10
/usr/bin/python3 "$src/tests/integration/check_recording_truth.py" "$session" "$work/points.txt" "$work/imu.txt" >"$work/truth.out"
rc=$?
cat "$work/truth.out"
check "the recorded points and IMU agree with the world at their stamps ($(grep FAIL "$work/truth.out" | head -1))" test $rc -eq 0

# The walk: held at its first pose until every device streams, then still for still_s.
"$livgm" log info "$session/log_000.mcap" --json >"$work/info.json"
first_scan=$(json 'j.topics.find(t => t.topic === "/livox/lidar").first_stamp_ns' <"$work/info.json")
# The sync service ran in-process: the camera trigger at 10 Hz, and the camera's frames carry
# the time of the trigger edge that exposed them.
edges=$(json 'j.sync.rising_edges.camera_trigger' <"$work/info.json")
matched=$(json 'j.sync.frames_matched' <"$work/info.json")
unmatched=$(json 'j.sync.frames_unmatched' <"$work/info.json")
echo "sync: $edges trigger edges, $matched frames on their edge, $unmatched with a fallback stamp"
check "the trigger ran at 10 Hz ($edges edges in ${duration} s)" holds "$edges >= ${duration}0 - 5"
# (The simulated camera follows the service's line a period late, setting the fake's trigger 2 ms
# ahead of the next edge from its own thread; with both cores busy under ctest -j2 up to 5 % of
# frames came off their edge and were flagged, not mismatched. A matcher fault, such as the frame-id wrap bug that left
# 31 % unmatched, stays far outside 10 %.)
check "the camera's frames are on their trigger edges, at most 10 % flagged ($matched matched, $unmatched not)" \
    holds "$matched >= (${duration} - 4) * 10 && $unmatched * 10 <= $matched"
# Each frame on its own edge, not the one before: its first packet follows the edge by the
# exposure and the transfer (about 30 ms), well under the 100 ms trigger period.
read -r _ nframes _ median _ maxlat < <(node "$src/tests/interop/frame_latency.mjs" "$session/log_000.mcap")
check "frames are stamped by their own edge (first packet $median ms after it, median of $nframes)" holds "$median < 60"
# The external IMU came over the (fake) CAN bus through the canimu driver, whole.
imu_samples=$(json 'j.topics.find(t => t.topic === "/imu/data").messages' <"$work/info.json")
imu_health=$(json '((d) => d ? `${d.device} lost ${d.reconnects} dropped ${d.lost_packets} malformed ${d.malformed_datagrams}` : "none")(j.devices.find(d => d.kind === "imu"))' <"$work/info.json")
check "/imu/data came through the CAN IMU driver at 200 Hz, nothing dropped ($imu_samples samples; $imu_health)" \
    holds "$imu_samples >= (${duration} - 1) * 200 && '$imu_health' === 'can0 mm7.10 lost 0 dropped 0 malformed 0'"
first_move=$(node -e '
  const rows = require("fs").readFileSync(process.argv[1], "utf8").split("\n").filter(l => l && l[0] !== "#").map(l => l.split(" ").map(Number));
  const moved = rows.find(r => Math.hypot(r[1] - rows[0][1], r[2] - rows[0][2], r[3] - rows[0][3]) > 0.001);
  console.log(moved ? moved[0] : "none");' "$session/gt/trajectory.tum")
echo "first scan at $first_scan ns, the rig first moves 1 mm at $first_move s"
check "the walk starts ${still}..$((still + 1)) s after the first scan (at $first_move s, first scan $first_scan ns)" \
    holds "$first_move - $first_scan / 1e9 >= $still && $first_move - $first_scan / 1e9 <= $still + 1"

"$livgm" lio "$session" --out "$work/offline" >/dev/null 2>"$work/lio.err"
check "livgm lio on the recording exits 0" test $? -eq 0
moving=$(json 'j.warnings.moving_start' <"$work/offline/lio_stats.json")
check "the LIO saw the rig still at the start (moving_start $moving)" test "$moving" = false
recorded=$(ate "$session/gt/trajectory.tum" "$work/offline/trajectory.tum")
live=$(ate "$session/gt/trajectory.tum" "$session/map/trajectory.tum")
echo "ATE: recorded $recorded m (live LIO $live m)"
# The bound is what the chain's own faults exceed: a walk that left while the Avia was coming up
# mapped 1.6 m off, and stamps a few milliseconds off fail the truth check above. It is not the
# issue's 2x of the same walk from `sim world`, which bench/chain_recordings.sh measures: before
# the voxel map's planes were fitted without the range noise, 3 of 7 recordings on 2026-12-24
# fell 4-10 cm off (CI failed at 10.0 cm) where generated walks gave at most 3 cm; since, twelve
# gave 0.9-3.4 cm against 1.8 cm generated, the worst 1.93x: too close to 2x for a test that
# must not fail by chance.
check "the recording maps within 20 cm ($recorded m)" holds "$recorded <= 0.20"
check "the live LIO of the recording gives the offline trajectory's ATE ($live vs $recorded m)" \
    holds "Math.abs($live - $recorded) <= 0.005"

# Replay as fast as the consumers take it, re-recorded and through the live LIO.
"$livgm" replay "$session" --rate 0 --out "$work/replay" --lio >/dev/null 2>"$work/replay.err"
rc=$?
check "replay exits 0 ($(tail -1 "$work/replay.err"))" test $rc -eq 0
replayed=$(ls -d "$work"/replay/*/ | head -1)
node "$src/tests/interop/compare_logs.mjs" "$session/log_000.mcap" "$replayed/log_000.mcap" >"$work/compare.out"
rc=$?
check "the replay re-recorded holds the same messages ($(grep -c identical "$work/compare.out") topics identical; $(grep FAIL "$work/compare.out" | head -1))" test $rc -eq 0
"$livgm" eval traj --gt "$work/offline/trajectory.tum" --est "$replayed/map/trajectory.tum" --json >"$work/replay_vs_offline.json"
apart=$(json 'j.unaligned_max_m' <"$work/replay_vs_offline.json")
matched=$(json 'j.matched' <"$work/replay_vs_offline.json")
check "the live LIO on the replay is the offline trajectory ($matched poses, at most $apart m apart)" \
    holds "$apart <= 0.001 && $matched >= $((duration * 8))"
check "the replay carries the ground truth along" test -s "$replayed/gt/trajectory.tum"

# At the recorded timing, part of the log: 5 s in, 3 s long, two topics.
start_ns=$(date +%s%N)
"$livgm" replay "$session" --from 5s --duration 3s --topics /livox/lidar,/imu/data --out "$work/part" >/dev/null 2>"$work/part.err"
wall=$(( ($(date +%s%N) - start_ns) / 1000000 ))
part=$(ls -d "$work"/part/*/ | head -1)
"$livgm" log info "$part/log_000.mcap" --json >"$work/part.json"
topics=$(json 'j.topics.map(t => t.topic).sort().join(",")' <"$work/part.json")
scans=$(json 'j.topics.find(t => t.topic === "/livox/lidar").messages' <"$work/part.json")
# --from counts in log time (when each message was received) from the first message played.
stamps="$src/tests/interop/topic_stamps.mjs"
first_played=$(for t in /imu/data /livox/lidar; do node "$stamps" "$session/log_000.mcap" $t log | head -1; done | sort -n | head -1)
first_imu=$(node "$stamps" "$part/log_000.mcap" /imu/data log | head -1)
echo "partial replay: topics $topics, $scans scans, $wall ms wall"
check "--topics plays only those topics ($topics)" test "$topics" = "/imu/data,/livox/lidar"
check "--duration 3s at rate 1 plays about 3 s of scans ($scans)" holds "$scans >= 26 && $scans <= 32"
check "--from 5s starts 5 s into the log (first IMU received $(( (first_imu - first_played) / 1000000 )) ms in)" \
    holds "($first_imu - $first_played) / 1e6 >= 5000 && ($first_imu - $first_played) / 1e6 <= 5010"

# Bad input: not a session, a bad --from.
"$livgm" replay "$work" --out "$work/bad" >/dev/null 2>"$work/bad.err"
rc=$?
check "replaying a folder that is not a session is exit 2 ($(cat "$work/bad.err"))" test $rc -eq 2
"$livgm" replay "$session" --from soon --out "$work/bad" >/dev/null 2>"$work/bad2.err"
rc=$?
check "a bad --from is exit 2 ($(cat "$work/bad2.err"))" test $rc -eq 2
finish
