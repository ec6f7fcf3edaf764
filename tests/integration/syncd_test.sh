#!/usr/bin/env bash
# livgm syncd as a user runs it (issue 14): the sim rig's fake GPIO lines with GPRMC on a
# pseudo-terminal, the PTP watch against Debian's linuxptp (ptp4l as master and slave on a veth
# pair between two network namespaces, software timestamping, the slave free-running so the
# shared system clock is never stepped), a master killed, the simulated Avia counting from the
# service's PPS, and bad rig files refused.
# Usage: syncd_test.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"

# A pseudo-terminal for the GPRMC line: python keeps the master side open and logs what comes.
python3 - "$work" <<'PY' &
import os, pty, select, sys, time
master, slave = pty.openpty()
open(sys.argv[1] + "/tty", "w").write(os.ttyname(slave))
end = time.time() + 12
with open(sys.argv[1] + "/serial.txt", "wb") as out:
    while time.time() < end:
        if select.select([master], [], [], 0.2)[0]:
            out.write(os.read(master, 4096)); out.flush()
PY
reader=$!
for _ in $(seq 50); do [[ -s $work/tty ]] && break; sleep 0.1; done
tty=$(cat "$work/tty")
cat >"$work/rig.yaml" <<YAML
rig: syncd_test
imus:
  - {name: imu, driver: sim, topic: /imu/data, rate_hz: 100}
world: {scene: box_room, trajectory: still}
sync:
  gpio_chip: fake
  camera_trigger: {line: 17, rate_hz: 30, width_us: 1000}
  pps: {line: 18, width_ms: 100}
  gprmc: {port: $tty, baud: 9600}
  capture:
    - {name: exposure, line: 22, edges: rising, fake_source: 17}
YAML
"$livgm" syncd --rig "$work/rig.yaml" --duration 3.5s --status-every 1s --json >"$work/syncd.json" 2>"$work/syncd.err"
rc=$?
check "syncd exits 0 ($(tail -1 "$work/syncd.err"))" test $rc -eq 0
wait $reader
last=$(tail -1 "$work/syncd.json")
edges=$(json 'j.trigger_edges' <<<"$last") pps=$(json 'j.pps_edges' <<<"$last")
captured=$(json 'j.captured_edges' <<<"$last") nmea=$(json 'j.nmea_sentences' <<<"$last")
echo "syncd: $edges trigger edges, $pps PPS, $nmea GPRMC, $captured captured"
check "30 Hz for 3.5 s ($edges edges)" holds "$edges >= 95 && $edges <= 110"
check "a PPS each second ($pps)" holds "$pps >= 3 && $pps <= 4"
check "every trigger edge came back through the captured input ($captured of $edges)" test "$captured" = "$edges"
sentences=$(grep -c '^\$GPRMC,[0-9]\{6\}\.00,A,' "$work/serial.txt")
check "one GPRMC per PPS on the serial line ($sentences for $pps PPS, $nmea sent)" holds "$sentences >= $pps - 1 && $sentences == $nmea"
check "the GPRMC date is today's UTC date" grep -q ",$(date -u +%d%m%y),,,A\*" "$work/serial.txt"

# Bad rig files: a clear error and exit 2.
printf 'rig: x\nimus:\n  - {name: imu, driver: sim}\nworld: {scene: box_room}\n' >"$work/nosync.yaml"
"$livgm" syncd --rig "$work/nosync.yaml" --duration 1s >/dev/null 2>"$work/nosync.err"
rc=$?
check "a rig without sync: is exit 2 ($(cat "$work/nosync.err"))" test $rc -eq 2
sed 's/  pps: {line: 18, width_ms: 100}//' "$work/rig.yaml" >"$work/nopps.yaml"
"$livgm" syncd --rig "$work/nopps.yaml" --duration 1s >/dev/null 2>"$work/nopps.err"
rc=$?
check "gprmc without pps is exit 2 naming the key ($(cat "$work/nopps.err"))" \
    bash -c "[[ $rc -eq 2 ]] && grep -q gprmc '$work/nopps.err'"
sed 's|gpio_chip: fake|gpio_chip: /dev/gpiochip42|; /fake_source/d; /capture:/d' "$work/rig.yaml" >"$work/nochip.yaml"
"$livgm" syncd --rig "$work/nochip.yaml" --duration 1s >/dev/null 2>"$work/nochip.err"
rc=$?
check "a chip that is not there is exit 1 and says so ($(cat "$work/nochip.err"))" \
    bash -c "[[ $rc -eq 1 ]] && grep -q 'gpiochip42' '$work/nochip.err'"

# The simulated rig with its Avia on PPS sync: the sync service's PPS line is the Avia's input,
# so its point stamps count from the generated edges (timestamp type 4) and the scans fall on
# the 100 ms grid of rig time, within the edges' lateness.
sed 's/^      time_sync: none .*/      time_sync: pps/' "$src/hw/rigs/sim.yaml" >"$work/sim_pps.yaml"
# 6 s: the Avia reports initialising for its first 2 s, and the driver finds it by its broadcast,
# once a second; under a fresh-clone ctest -j2 the scans began only 2.7 s into a 5 s recording.
"$livgm" record --rig "$work/sim_pps.yaml" --duration 6s --out "$work/rec" >/dev/null 2>"$work/rec.err"
rc=$?
check "record of the sim rig on PPS sync exits 0 ($(tail -1 "$work/rec.err"))" test $rc -eq 0
log=$(ls "$work"/rec/*/log_000.mcap)
"$livgm" log info "$log" >"$work/rec.info"
check "the Avia reports its time sync as PPS" grep -q "time sync: PPS" "$work/rec.info"
node "$src/tests/interop/topic_stamps.mjs" "$log" /livox/scan_info >"$work/scans.txt"
off_grid=$(node -e '
  const s = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n").map(BigInt);
  // Before the first PPS edge (up to a second of scans) the stamps count from power-on; from
  // the first scan on the grid on, they are within 1 ms of it but where a PPS edge itself came
  // late (once 2.35 ms, under a fresh-clone ctest -j2: the software PPS shares the cores).
  const off = s.map(t => Number(t % 100000000n));
  const locked = off.slice(Math.max(0, off.findIndex(o => o < 1000000)));
  const on = locked.filter(o => o < 1000000);
  console.log(on.length, locked.length, s.length, Math.max(...on));' "$work/scans.txt")
read -r on locked total worst <<<"$off_grid"
echo "PPS: $on of the $locked scans from the first on the 100 ms grid ($total in all), the furthest $worst ns after it"
check "the scans after the first PPS edge start on the 100 ms grid ($on of $locked, worst $worst ns)" \
    holds "$on >= $locked - 2 && $on >= 15 && $total - $locked <= 11 && $worst < 1000000"

# PTP: two namespaces joined by a veth pair.
if ! command -v ptp4l >/dev/null || ! ip netns add livgm-ptp-m 2>/dev/null; then
    echo "SKIP: PTP part: needs linuxptp and network namespaces (root)"
    finish
    exit $?
fi
ip netns add livgm-ptp-s
cleanup() {
    kill $master_pid $slave_pid 2>/dev/null
    ip netns del livgm-ptp-m 2>/dev/null
    ip netns del livgm-ptp-s 2>/dev/null
}
trap cleanup EXIT
ip link add livgm-ptp0 type veth peer name livgm-ptp1
ip link set livgm-ptp0 netns livgm-ptp-m
ip link set livgm-ptp1 netns livgm-ptp-s
ip -n livgm-ptp-m addr add 10.233.0.1/24 dev livgm-ptp0
ip -n livgm-ptp-s addr add 10.233.0.2/24 dev livgm-ptp1
ip -n livgm-ptp-m link set livgm-ptp0 up
ip -n livgm-ptp-s link set livgm-ptp1 up
# Fast announce and sync intervals so the election and the first offsets take seconds.
fast=(--logAnnounceInterval -2 --announceReceiptTimeout 2 --logSyncInterval -3 --logMinDelayReqInterval -3)
ip netns exec livgm-ptp-m ptp4l -i livgm-ptp0 -S -4 -m --priority1 10 --free_running 1 "${fast[@]}" \
    --uds_address "$work/ptp-master.sock" >"$work/ptp-master.log" 2>&1 &
master_pid=$!
ip netns exec livgm-ptp-s ptp4l -i livgm-ptp1 -S -4 -m -s --free_running 1 "${fast[@]}" \
    --uds_address "$work/ptp-slave.sock" >"$work/ptp-slave.log" 2>&1 &
slave_pid=$!
cat >"$work/ptp.yaml" <<YAML
rig: syncd_ptp
imus:
  - {name: imu, driver: sim, topic: /imu/data}
world: {scene: box_room, trajectory: still}
sync:
  ptp: {uds_address: $work/ptp-slave.sock, offset_limit_us: 1000000}
YAML
"$livgm" syncd --rig "$work/ptp.yaml" --duration 14s --status-every 1s --json >"$work/ptp.json" 2>"$work/ptp.err" &
syncd=$!
sleep 8
kill $master_pid
wait $syncd
rc=$?
check "syncd with ptp exits 0" test $rc -eq 0
node -e '
  const lines = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n").map(JSON.parse);
  for (const l of lines) console.log(`  ${l.ptp.port_state} master ${l.ptp.master_present} offset ${l.ptp.offset_ns} ns delay ${l.ptp.path_delay_ns} ns ${l.last_error}`);
' "$work/ptp.json"
synced=$(node -e '
  const lines = require("fs").readFileSync(process.argv[1], "utf8").trim().split("\n").map(JSON.parse);
  console.log(lines.some(l => ["UNCALIBRATED", "SLAVE"].includes(l.ptp.port_state) && l.ptp.master_present && l.ptp.path_delay_ns > 0) ? 1 : 0);
' "$work/ptp.json")
check "syncd reports the slave's state, offset and path delay while the master runs" test "$synced" = 1
last=$(tail -1 "$work/ptp.json")
check "a killed master shows as lost ($(json 'j.ptp.port_state + " " + j.last_error' <<<"$last"))" \
    holds "$(json 'JSON.stringify(j.last_error)' <<<"$last").includes('no PTP master')"
finish
