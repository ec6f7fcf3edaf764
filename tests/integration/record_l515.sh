#!/usr/bin/env bash
# The L515 on the real driver path (issue 15): `livgm record` on hw/rigs/sim_l515.yaml, whose
# two L515 streams are simulated twins serving Z16 and YUYV frames through fake V4L2 nodes
# that behave as uvcvideo, read by the l515 driver. Checks what a user would: both streams are
# in the log as 16UC1 millimetres and rgb8 with the rig file's sizes, on the camera's 30 Hz
# grid (stamped from the buffers' start-of-frame times, not from when the renderer finished),
# with plausible depths, health on their status topics, and a wrong mode refused at the start.
# Usage: record_l515.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"

"$livgm" record --rig "$src/hw/rigs/sim_l515.yaml" --duration 6s --out "$work/rec" >/dev/null 2>"$work/rec.err"
rc=$?
check "record exits 0 ($(tail -1 "$work/rec.err"))" test $rc -eq 0
log=$(ls "$work"/rec/*/log_000.mcap | head -1)
node "$src/tests/interop/check_mcap.mjs" "$log" --expect-topics /l515/depth/image_raw,/l515/color/image_raw,/l515/depth/camera_info,/l515/color/camera_info,/l515/depth/status,/l515/color/status >"$work/check.txt" 2>&1
check "third-party readers decode the log ($(tail -1 "$work/check.txt"))" test $? -eq 0
"$livgm" log info "$log" --json >"$work/info.json"
for stream in depth color; do
    node "$src/tests/interop/image_stats.mjs" "$log" /l515/$stream/image_raw >"$work/$stream.txt"
    frames=$(wc -l <"$work/$stream.txt")
    # Rendering the L515 is slower than real time here, so the twin skips what it cannot send
    # in time; what it sends must come through.
    check "$stream: $frames frames through the driver (at least 10 in 6 s)" test "$frames" -ge 10
    device=$(json "(j.devices.find(d => d.topic === '/l515/$stream/status') || {}).device" <"$work/info.json")
    check "$stream: the status names the V4L2 node ($device)" grep -q "on /dev/sim-l515_$stream" <<<"$device"
    failed=$(json "(d => d.failed_frames + d.malformed_datagrams + d.missing_frames)(j.devices.find(d => d.topic === '/l515/$stream/status'))" <"$work/info.json")
    check "$stream: no failed, short or lost frames ($failed)" test "$failed" = 0
    # Consecutive stamps are whole 30 Hz periods apart (within 0.3 ms): the buffer time.
    off=$(awk 'NR > 1 { d = ($1 - p) / 1e6; k = int(d / 33.3333 + 0.5); e = d - k * 33.3333; if (e < 0) e = -e; if (e > m) m = e } { p = $1 } END { printf "%.3f", m }' "$work/$stream.txt")
    check "$stream: stamps on the 30 Hz grid (worst $off ms off)" holds "$off < 0.3"
done
read -r _ encoding width height valid median < <(sed -n 5p "$work/depth.txt")
check "depth is 16UC1 1024x768 ($encoding ${width}x$height)" test "$encoding $width $height" = "16UC1 1024 768"
check "depth in millimetres: median $median mm, $valid with a return (box_room: 0.5-9 m, most pixels)" \
    holds "$median > 500 && $median < 9000 && $valid > 0.5"
read -r _ encoding width height _ median < <(sed -n 5p "$work/color.txt")
check "colour is rgb8 1280x720 ($encoding ${width}x$height)" test "$encoding $width $height" = "rgb8 1280 720"

# A mode the L515 does not have is refused before anything records, naming the sizes it has.
sed 's/    width: 1024/    width: 800/' "$src/hw/rigs/sim_l515.yaml" >"$work/bad.yaml"
"$livgm" record --rig "$work/bad.yaml" --duration 1s --out "$work/bad" >/dev/null 2>"$work/bad.err"
rc=$?
check "a wrong L515 size is exit 2 (got $rc)" test $rc -eq 2
check "the error names the L515's sizes ($(tail -1 "$work/bad.err"))" grep -q "1024x768, 640x480, 320x240" "$work/bad.err"
finish
