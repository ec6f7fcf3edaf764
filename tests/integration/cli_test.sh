#!/usr/bin/env bash
# What a user meets at the command line: help everywhere, and clear errors with the documented
# exit codes for bad input (DESIGN.md §7), never a crash.
# Usage: cli_test.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
pass=0

# expect CODE PATTERN CMD...: CMD exits with CODE and its output matches PATTERN.
expect() {
    local code=$1 pattern=$2
    shift 2
    local out rc
    out=$("$@" 2>&1)
    rc=$?
    if [[ $rc -ne $code ]] || ! grep -Eq -- "$pattern" <<<"$out"; then
        echo "FAIL: '$*' exited $rc (expected $code), output did not match /$pattern/ or did:"
        sed 's/^/    /' <<<"$out" | head -20
        failures=$((failures + 1))
    else
        pass=$((pass + 1))
    fi
}

expect 0 "Subcommands:" "$livgm" --help
expect 0 "--rig" "$livgm" record --help
expect 0 "info" "$livgm" log --help
expect 0 "--json" "$livgm" log info --help
expect 2 "subcommand is required" "$livgm"
expect 2 "--rig is required" "$livgm" record
expect 2 "subcommand is required|not expected" "$livgm" bogus

# Bad logs: a text file, an empty file, a missing file, a truncated recording.
echo "not a log" >"$work/notes.txt"
: >"$work/empty.mcap"
expect 2 "not an MCAP file" "$livgm" log info "$work/notes.txt"
expect 2 "empty" "$livgm" log info "$work/empty.mcap"
expect 2 "cannot open" "$livgm" log info "$work/missing.mcap"

log=$("$livgm" record --rig "$src/hw/rigs/sim.yaml" --duration 3s --out "$work/rec" 2>/dev/null)
expect 0 "health: complete" "$livgm" log info "$log"
expect 0 '"health": "complete"' "$livgm" log info --json "$log"
size=$(stat -c %s "$log")
head -c $((size * 8 / 10)) "$log" >"$work/cut.mcap"
expect 1 "health: truncated: the file ends inside a" "$livgm" log info "$work/cut.mcap"
expect 1 '/imu/data +sensor_msgs/msg/Imu +[1-9][0-9]*' "$livgm" log info "$work/cut.mcap"
expect 1 '"health": "truncated"' "$livgm" log info --json "$work/cut.mcap"

# Bad rig files and arguments.
sed 's/rate_hz: 200/rate_hzz: 200/' "$src/hw/rigs/sim.yaml" >"$work/typo.yaml"
line=$(grep -n 'rate_hzz' "$work/typo.yaml" | cut -d: -f1)
expect 2 "typo.yaml:$line: imus\[0\].rate_hzz: unknown key \(did you mean 'rate_hz'\?\)" \
    "$livgm" record --rig "$work/typo.yaml" --duration 1s --out "$work/rec"
expect 2 "cannot open" "$livgm" record --rig "$work/nope.yaml" --out "$work/rec"
expect 2 "not a duration" "$livgm" record --rig "$src/hw/rigs/sim.yaml" --duration soon --out "$work/rec"
expect 2 "not one of zstd, lz4, none" "$livgm" record --rig "$src/hw/rigs/sim.yaml" --compression bz2 --out "$work/rec"
sed 's/broadcast_code: "SIMAVIA00000001"/broadcast_code: "SHORT"/' "$src/hw/rigs/sim.yaml" >"$work/code.yaml"
expect 2 "lidars\[0\].broadcast_code: a broadcast code has 15 characters" "$livgm" record --rig "$work/code.yaml" --out "$work/rec"
sed 's/ip: 127.0.0.2 /ip: 127.0.0.256 /' "$src/hw/rigs/sim.yaml" >"$work/ip.yaml"
expect 2 "simulator.ip: '127.0.0.256' is not an IPv4 address" "$livgm" record --rig "$work/ip.yaml" --out "$work/rec"

# The simulated Avia as its own process.
expect 0 "--broadcast-code" "$livgm" sim avia --help
expect 0 "0/0x09  get IP information  *request 0 B, reply 14 B" "$livgm" sim avia --help
expect 0 "1/0x04  fan on/off  *not on an Avia" "$livgm" sim avia --help
expect 0 "SIGUSR1  toggles the error state" "$livgm" sim avia --help
expect 2 "--ip is required" "$livgm" sim avia
expect 2 "15 characters" "$livgm" sim avia --ip 127.0.0.70 --broadcast-code ABC
expect 2 "not an IPv4 address" "$livgm" sim avia --ip 127.0.0.999
expect 2 "only to loopback" "$livgm" sim avia --ip 127.0.0.70 --host 192.0.2.1 --duration 1s
expect 0 "broadcasts: [1-9]" "$livgm" sim avia --ip 127.0.0.70 --discovery-port 56300 --duration 1500ms

# A port already taken is a clear error, not a silent half-working recording.
rm -f "$work/holder.ready"
python3 -c 'import socket,sys,time; s=socket.socket(socket.AF_INET,socket.SOCK_DGRAM); s.bind(("0.0.0.0",56301)); open(sys.argv[1],"w").close(); time.sleep(6)' "$work/holder.ready" &
holder=$!
# Wait until the port is really taken: on a loaded machine python can take a while to start.
for _ in $(seq 100); do [[ -e $work/holder.ready ]] && break; sleep 0.05; done
printf 'rig: taken\nlidars:\n  - name: avia\n    driver: livox\n    discovery_port: 56301\n' >"$work/taken.yaml"
expect 1 "cannot bind UDP 0.0.0.0:56301: Address already in use" "$livgm" record --rig "$work/taken.yaml" --duration 1s --out "$work/rec"
kill $holder 2>/dev/null

# Session layout (DESIGN.md §6).
session=$(dirname "$log")
[[ $(basename "$session") =~ ^[0-9]{8}-[0-9]{6}-sim$ ]] || { echo "FAIL: session folder name $session"; failures=$((failures + 1)); }
for f in rig.yaml session.json log_000.mcap; do
    [[ -s $session/$f ]] || { echo "FAIL: $session/$f missing"; failures=$((failures + 1)); }
done
grep -q '"stop_reason": "duration reached"' "$session/session.json" || { echo "FAIL: session.json stop_reason"; failures=$((failures + 1)); }

echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
