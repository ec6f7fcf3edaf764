#!/usr/bin/env bash
# livgm record --lio --map (issue 12, point 7): the Gaussian map trains while the simulated rig
# is recorded. Frames join as they come and the LIO's new points add Gaussians; its training
# time stays within the budget per second of data and the recording loses nothing to it (no
# queue drops, every device at its rate). At the end the map folder holds what livgm train
# writes, and its held-out PSNR is printed beside an offline livgm train of the same log with
# the same number of iterations. Bad input is refused before recording, with exit 2.
# Usage: live_map.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"
cd "$src" || exit 1
seconds=14 budget=0.4
"$livgm" record --rig hw/rigs/sim.yaml --duration ${seconds}s --out "$work" --lio --map --map-budget $budget \
    >"$work/out" 2>"$work/err"
rc=$?
check "record --lio --map exits 0 ($(tail -1 "$work/err"))" test $rc -eq 0
session=$(dirname "$(tail -1 "$work/out")")
map=$session/map
for f in trajectory.tum points.ply gaussians.ply checkpoint.bin train_stats.json renders/held_out_0_render.png; do
    check "map/ has $f" test -s "$map/$f"
done
stats() { json "$1" <"$map/train_stats.json"; }
live=$(stats j.held_out_psnr_db) untrained=$(stats j.held_out_psnr_before_db) its=$(stats j.iterations_done)
spent=$(stats 'j.training_seconds + j.growing_seconds') data=$(stats j.data_seconds)
echo "live map: $its iterations, $spent s training and growing over $data s of data (budget $budget s/s), $(stats j.gaussians) Gaussians" \
     "($(stats j.gaussians_from_lidar) from the LiDAR), $(stats j.training_frames) training and" \
     "$(stats j.held_out_frames) held-out frames; held-out PSNR $live dB, $untrained dB untrained"
check "it says it trained live" test "$(stats j.live)" = true
# How many iterations fit depends on what the devices leave of the two cores: 38-105 here.
check "it trained ($its iterations)" holds "$its >= 15"
# One run of iterations may end past the budget: about 0.2 s and one iteration.
check "training stayed within the budget ($spent s for $data s)" holds "$spent <= $budget * $data + 0.6"
check "frames kept joining: the last held-out frame is from the walk's last seconds" \
    holds "$(stats j.held_out_frames) >= $(( (seconds - 4) * 10 / 8 - 2 ))"
# Untrained is the LiDAR start as training starts it, on the frames' mean colour where nothing
# covers (about 21.5 dB; on black, before 2026-12-25, about 10). The first iterations add about
# 0.03 dB each (35 gave 21.5 -> 22.5 dB); the map's figures do not vary from run to run, so
# anything over a few tenths is training.
check "training helped ($untrained -> $live dB after $its iterations)" holds "$live >= $untrained + 0.3"
s() { json "$1" <"$session/session.json"; }
check "nothing dropped: $(s 'j.queues.map(q => q.consumer + " " + q.dropped).join(", ")')" \
    test "$(s 'j.queues.reduce((a, q) => a + q.dropped, 0)')" -eq 0
# The devices kept their rates: the camera and the LiDAR at 10 Hz over the recording, the IMUs at 200.
for topic_rate in /camera/image_raw:10 /livox/lidar:10 /livox/imu:200 /imu/data:200; do
    topic=${topic_rate%:*} rate=${topic_rate#*:}
    n=$(s "j.recorder.topics['$topic'].messages")
    check "$topic kept its rate ($n in ${seconds} s)" holds "$n >= 0.9 * $rate * ($seconds - 2)"
done
# The chain test's bound for a recorded walk (twice the generated walk's mean is 4.2 cm).
ate=$("$livgm" eval traj --gt "$session/gt/trajectory.tum" --est "$map/trajectory.tum" --json | json j.ate_rmse_m)
check "the live LIO beside it stayed accurate ($ate m)" holds "$ate <= 0.05"

# Beside it: livgm train offline on the same log and poses, as many iterations.
mkdir -p "$session/offline"
cp "$map"/{trajectory.tum,points.ply,voxel_planes.ply} "$session/offline/"
"$livgm" train "$session" --out "$session/offline" --iterations "$its" >/dev/null 2>"$work/train.err"
check "offline train exits 0 ($(tail -1 "$work/train.err"))" test $? -eq 0
offline=$(json j.held_out_psnr_db <"$session/offline/train_stats.json")
echo "held-out PSNR after $its iterations: live $live dB, offline $offline dB"
# Live, the last frames joined late and got fewer iterations than the first ones.
check "the live map is within 4 dB of the offline one ($live vs $offline)" holds "$live >= $offline - 4"

# The same log replayed as fast as it goes, keeping at most 40 training frames: the map lets
# every other one go when it is full, and with no time to train says so.
"$livgm" replay "$session" --rate 0 --lio --map --map-max-frames 40 --out "$work/replay" >"$work/replay.out" 2>"$work/replay.err"
check "replay --lio --map exits 0 ($(tail -1 "$work/replay.err"))" test $? -eq 0
replayed=$(ls -d "$work"/replay/*/map)
r() { json "$1" <"$replayed/train_stats.json"; }
check "it kept at most 40 training frames ($(r j.training_frames), $(r j.frames_let_go) let go)" \
    holds "$(r j.training_frames) <= 40 && $(r j.training_frames) >= 20 && $(r j.frames_let_go) > 0"
check "it kept held-out frames from the whole log ($(r j.held_out_frames))" holds "$(r j.held_out_frames) >= 3"
check "it says it had no time to train" grep -q "no time to train" "$work/replay.err"

# Bad input: refused before anything is recorded.
refused() {  # refused NAME EXPECTED RIG ARGS...: exit 2, and the message says EXPECTED
    local name=$1 expected=$2 rig=$3
    "$livgm" record --rig "$rig" --duration 1s --out "$work/bad" "${@:4}" >/dev/null 2>"$work/$name.err"
    local rc=$?
    check "$name: exit 2 and says '$expected' (rc $rc: $(cat "$work/$name.err"))" \
        bash -c "test $rc -eq 2 && grep -q '$expected' '$work/$name.err'"
}
refused "--map without --lio" "add --lio" hw/rigs/sim.yaml --map
refused "--map on a rig without a camera" "no camera" hw/rigs/sim_lidar_imu.yaml --lio --map
grep -v "extrinsic: {translation: \[0.05, 0, -0.06\]" hw/rigs/sim.yaml >"$work/no_extrinsic.yaml"
refused "--map with a camera without extrinsic" "no extrinsic" "$work/no_extrinsic.yaml" --lio --map
check "nothing was recorded for the refused runs" test ! -e "$work/bad"
finish
