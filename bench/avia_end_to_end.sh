#!/usr/bin/env bash
# End to end on loopback at the Avia's full rate: a simulated Avia process -> the livox driver ->
# the recorder, for DURATION (default 60 s). Reports lost packets (the target is zero) and the
# CPU the driver thread, the recorder thread, the whole recording process and the simulator
# used, as a share of one core.
# Usage: bench/avia_end_to_end.sh [LIVGM] [DURATION_S] [RETURN_MODE]
set -euo pipefail
livgm=${1:-build/release/apps/livgm} duration=${2:-60} mode=${3:-single}
work=$(mktemp -d /tmp/livgm-e2e.XXXXXX)
ip=127.0.0.80 port=56400
cat >"$work/rig.yaml" <<RIG
rig: e2e
lidars:
  - name: avia
    driver: livox
    discovery_port: $port
    return_mode: $mode
RIG
ticks=$(getconf CLK_TCK)
cpu_of() { awk '{print $14 + $15}' "$1" 2>/dev/null || echo 0; }  # utime + stime of a /proc stat file

"$livgm" sim avia --ip $ip --discovery-port $port --init-seconds 1 >"$work/sim.log" 2>&1 &
sim=$!
"$livgm" record --rig "$work/rig.yaml" --duration "${duration}s" --out "$work/out" >"$work/record.out" 2>"$work/record.err" &
rec=$!
sleep $((duration - 1))
# Per-thread CPU, read just before the recording ends (threads are named: livox-io, recorder).
driver=0 recorder=0
for task in /proc/$rec/task/*; do
    case $(cat "$task/comm") in
        livox-io) driver=$(cpu_of "$task/stat") ;;
        recorder) recorder=$(cpu_of "$task/stat") ;;
    esac
done
process=$(cpu_of /proc/$rec/stat)
simulator=$(cpu_of /proc/$sim/stat)
wait $rec
kill $sim && wait $sim || true
log=$(cat "$work/record.out")
json=$("$livgm" log info --json "$log")
node -e '
const [json, session, duration, ticks, driver, recorder, proc, sim, mode] = process.argv.slice(1);
const info = JSON.parse(json), s = JSON.parse(require("fs").readFileSync(session));
const avia = s.devices.find((d) => d.name === "avia").counters;
const lidar = info.topics.find((t) => t.topic === "/livox/lidar");
const pct = (t) => (100 * t / ticks / (duration - 1)).toFixed(1) + " %";
console.log(`return mode ${mode}, ${duration} s recorded`);
console.log(`packets received       ${avia.packets} (${(avia.packets / (duration - 2)).toFixed(0)}/s while streaming)`);
console.log(`points received        ${avia.points}`);
console.log(`lost packets           ${avia.lost_packets}`);
console.log(`malformed / strangers  ${avia.malformed_datagrams} / ${avia.stranger_datagrams}`);
console.log(`scans recorded         ${lidar.messages} at ${lidar.rate_hz.toFixed(2)} Hz, largest gap ${(lidar.largest_gap_ns / 1e6).toFixed(1)} ms`);
console.log(`queue drops            ${s.recorder.queue_drops}`);
console.log(`CPU, share of one core: driver thread ${pct(driver)}, recorder thread ${pct(recorder)}, ` +
            `whole record process ${pct(proc)}, simulator process ${pct(sim)}`);
process.exit(avia.lost_packets === 0 && s.recorder.queue_drops === 0 ? 0 : 1);
' "$json" "$(dirname "$log")/session.json" "$duration" "$ticks" "$driver" "$recorder" "$process" "$simulator" "$mode"
rc=$?
rm -rf "$work"
exit $rc
