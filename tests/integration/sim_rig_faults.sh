#!/usr/bin/env bash
# The sync service on the simulated rig with faults put in (issue 14, point 6): the camera
# trigger's edge records lost, duplicated and spurious (sync.fake_faults), a camera that lets
# triggers pass without exposing, a camera clock of its own (-50 ppm, -3 ms) and a LiDAR clock
# of its own (+50 ppm, +3 ms). Recorded, then judged by what the simulator knows: every frame
# that took an edge took its own edge and time (tests/interop/trigger_truth.mjs), and the
# LiDAR's and the camera's clock models are within 100 us and 1 ppm of their simulated clocks
# (tests/interop/clock_truth.mjs).
# Usage: sim_rig_faults.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"
duration=30

sed -e 's/simulator: {ip: 127.0.0.1, serial: SIMCA013}/simulator: {ip: 127.0.0.1, serial: SIMCA013, missed_triggers: 0.01, clock: {drift_ppm: -50, offset_ms: -3}}/' \
    -e 's/^\(      time_sync: none.*\)$/\1\n      clock: {drift_ppm: 50, offset_ms: 3}/' "$src/hw/rigs/sim.yaml" >"$work/rig.yaml"
echo "  fake_faults: {lost_edges: 0.03, duplicated_edges: 0.03, spurious_edges: 0.05, seed: 1}" >>"$work/rig.yaml"
check "the rig has both clocks and the faults" test "$(grep -c 'clock: {drift_ppm\|fake_faults' "$work/rig.yaml")" = 3

"$livgm" record --rig "$work/rig.yaml" --duration ${duration}s --out "$work/rec" >/dev/null 2>"$work/rec.err"
rc=$?
check "record exits 0 ($(tail -1 "$work/rec.err"))" test $rc -eq 0
session=$(ls -d "$work"/rec/*/ | head -1)
log=$session/log_000.mcap
counter() { json "j.devices.find(d => d.name === '$1').counters.$2" <"$session/session.json"; }
avia_on=$(counter avia-sim clock_power_on_ns)
camera_on=$(counter camera-sim clock_power_on_ns)
missed=$(counter camera-sim missed_triggers)
check "the camera let triggers pass without exposing ($missed)" holds "$missed >= 1"

truth=$(node "$src/tests/interop/trigger_truth.mjs" "$log" 100 "$camera_on" -50 -3)
rc=$?
echo "frames against edges: $truth"
field() { json "j.$1" <<<"$truth"; }
check "the edge records were lost, duplicated and spurious ($(field lost), $(field duplicates), $(field spurious))" \
    holds "$(field lost) >= 1 && $(field duplicates) >= 1 && $(field spurious) >= 1"
check "no frame took an edge other than its own ($(field wrong); first: $(field 'first_wrong[0] && JSON.stringify(j.first_wrong[0])'))" \
    test $rc -eq 0
# A frame whose edge record was lost is flagged (nothing else is right); so is the frame that
# starts an acquisition, until the next confirms the latency. Under a full ctest -j2 a few more
# came off their edge and were flagged in the sim_rig_chain runs, never mismatched.
with_edge=$(( $(field right) + $(field flagged_wrong) ))
check "frames with an edge on record got it: $(field right) of $with_edge ($(field flagged_wrong) flagged, $(field flagged_lost_edge) flagged for a lost edge)" \
    holds "$(field right) >= 0.95 * $with_edge && $with_edge >= ($duration - 4) * 10 * 0.9"

# One device clock's model against its simulated clock: within 100 us and 1 ppm.
# Usage: check_clock WHO CLOCK POWER_ON_NS DRIFT_PPM OFFSET_MS
check_clock() {
    local who=$1 clock
    clock=$(node "$src/tests/interop/clock_truth.mjs" "$log" "$2" "$3" "$4" "$5")
    echo "the $who's clock model against its simulated clock: $clock"
    check "the $who clock's offset is within 100 us of the truth ($(json 'j.offset_error_us' <<<"$clock") us)" \
        holds "Math.abs($(json 'j.offset_error_us' <<<"$clock")) <= 100"
    check "the $who clock's drift is within 1 ppm of the truth ($(json 'j.drift_error_ppm' <<<"$clock") ppm)" \
        holds "Math.abs($(json 'j.drift_error_ppm' <<<"$clock")) <= 1"
}
check_clock LiDAR lidar/avia "$avia_on" 50 3
# The camera's model is fed by its timestamp latch, not by the frames' arrival (which carries
# the exposure, render and transfer); the trigger edges still give the frames their stamps.
check_clock camera camera/camera "$camera_on" -50 -3
finish
