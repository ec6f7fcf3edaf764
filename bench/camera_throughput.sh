#!/usr/bin/env bash
# The camera path's throughput (issue 13, point 8): 1280x1024 BayerRG8 frames from a GigE Vision
# camera on loopback through the Aravis driver into the recorder. The camera is Aravis's fake
# (arv-fake-gv-camera-0.8: its test pattern costs nothing to draw, so the protocol, the driver
# and the recorder are what is measured); the rig holds only the camera, so the process's CPU is
# the driver's and the recorder's. Reports, at 30 Hz for DURATION: frames recorded against the
# frames the camera sent, failed buffers and underruns, recorder drops, CPU, and the latency from the frame's
# stamp (the fake stamps on the rig clock) to its publication, p50 and p99; then the rate
# sweep: the highest rate with zero loss over 10 s each.
# Usage: bench/camera_throughput.sh BUILD WORKDIR [DURATION_S]
set -uo pipefail
livgm=$1/apps/livgm work=$2 duration=${3:-60}
src=$(cd "$(dirname "$0")/.." && pwd)
source "$src/tests/integration/check_lib.sh"
mkdir -p "$work"
pkill -f arv-fake-gv-camera-0.8 2>/dev/null
arv-fake-gv-camera-0.8 -i 127.0.0.1 -s BENCH01 >/dev/null 2>&1 &
fake=$!
trap 'kill $fake 2>/dev/null' EXIT
sleep 1

rig() {  # RATE
    cat <<YAML
rig: camera_bench
cameras:
  - name: camera
    driver: aravis
    width: 1280
    height: 1024
    rate_hz: $1
    encoding: bayer_rggb8
    intrinsics: [800, 800, 640, 512]
    exposure_us: 1000
    aravis: {device: 127.0.0.1, trigger: free, device_clock: rig, buffers: 16}
YAML
}

run() {  # RATE SECONDS -> prints "recorded sent failed drops cpu_s log"
    local rate=$1 seconds=$2 out=$work/rate-$1
    rm -rf "$out" && mkdir -p "$out"
    rig "$rate" >"$out/rig.yaml"
    /usr/bin/time -f "%U %S" -o "$out/time" "$livgm" record --rig "$out/rig.yaml" --duration "${seconds}s" \
        --out "$out/rec" >/dev/null 2>"$out/rec.err"
    local log=$(ls "$out"/rec/*/log_000.mcap)
    "$livgm" log info "$log" --json >"$out/info.json"
    local recorded=$(json '(j.topics.find(t => t.topic === "/camera/image_raw") || {messages: 0}).messages' <"$out/info.json")
    local failed=$(json '((d) => d.failed_frames + d.underruns + d.missing_frames)(j.devices.find(d => d.kind === "camera") || {failed_frames: 0, underruns: 0, missing_frames: 0})' <"$out/info.json")
    # What the camera sent: every frame the stream completed, failed, had no buffer for or saw
    # skipped by frame id. (A camera that falls short of its nominal rate sends fewer: printed.)
    local sent=$(json '((d) => d.completed_frames + d.failed_frames + d.underruns + d.missing_frames)(j.devices.find(d => d.kind === "camera"))' <"$out/info.json")
    local drops=$(json 'Object.values(j.drops || {}).reduce((a, b) => a + Number(b), 0)' <"$out/info.json")
    local cpu=$(awk '{ print $1 + $2 }' "$out/time")
    local nominal=$(json "Math.round(((t) => (t.last_stamp_ns - t.first_stamp_ns) / 1e9 * $rate + 1)(j.topics.find(t => t.topic === '/camera/image_raw')))" <"$out/info.json")
    echo "$recorded $sent $failed $drops $cpu $log $nominal"
}

read recorded sent failed drops cpu log nominal < <(run 30 "$duration")
latency=$(node "$src/bench/topic_latency.mjs" "$log" /camera/image_raw)
echo "30 Hz for ${duration} s: $recorded frames recorded of $sent sent (the fake's own rate gave $nominal at 30 Hz), $failed failed, underrun or skipped, $drops recorder drops"
echo "CPU (driver + recorder): $cpu s for $duration s = $(node -e "console.log(($cpu / $duration * 100).toFixed(1))") % of one core"
echo "latency from stamp to publication: $latency"
check "30 Hz: no frame lost between the camera and the log ($recorded of $sent, $failed failed, $drops dropped)" \
    holds "$recorded >= $sent && $failed == 0 && $drops == 0"

best=0
for rate in ${RATES:-60 100 150 200 300}; do
    read recorded sent failed drops cpu log nominal < <(run $rate 10)
    echo "$rate Hz for 10 s: $recorded recorded of $sent sent (nominal $nominal), $failed failed, underrun or skipped, $drops dropped, CPU $cpu s"
    if (( recorded >= sent && failed == 0 && drops == 0 )); then
        best=$(node -e "console.log(Math.max($best, $sent / 10))")
    else
        break
    fi
done
echo "highest rate carried with zero loss on loopback: $best frames/s (asked for up to ${RATES:-300} Hz; past 100 to 140 frames/s the fake itself sends no faster)"
finish
