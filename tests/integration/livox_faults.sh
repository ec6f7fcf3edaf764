#!/usr/bin/env bash
# A field session that goes wrong, end to end with real processes and sockets: the simulated
# Avia reports an error, loses its time-sync source, then dies and comes back. Recording must
# go on, and `livgm log info` must tell the whole story.
# Usage: livox_faults.sh LIVGM WORKDIR
set -uo pipefail
livgm=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
ip=127.0.0.60 port=56200 code=3JEDJ000000FAUL
cat >"$work/rig.yaml" <<RIG
rig: faults
lidars:
  - name: avia
    driver: livox
    broadcast_code: "$code"
    discovery_port: $port
RIG
sim() { "$livgm" sim avia --ip $ip --discovery-port $port --broadcast-code $code --init-seconds 0.5 >>"$work/sim.log" 2>&1 & sim_pid=$!; }
sim
"$livgm" record --rig "$work/rig.yaml" --duration 14s --out "$work/out" >"$work/record.out" 2>"$work/record.err" &
record_pid=$!
sleep 3
kill -USR1 $sim_pid; sleep 1.5; kill -USR1 $sim_pid   # an error state for 1.5 s
kill -USR2 $sim_pid; sleep 1.5                        # then the time-sync source goes away
kill -TERM $sim_pid; wait $sim_pid                    # then the device dies
restart=$(date +%s%N)
sleep 1; sim                                          # and comes back
wait $record_pid
record_rc=$?
kill -TERM $sim_pid; wait $sim_pid

failures=0 pass=0
check() {  # check DESCRIPTION COMMAND...
    if "${@:2}"; then pass=$((pass + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi
}
log=$(cat "$work/record.out")
info=$("$livgm" log info "$log")
info_rc=$?
json=$("$livgm" log info --json "$log")
echo "$info"
check "record exits 0 (was $record_rc)" test $record_rc -eq 0
check "log info exits 0 for a complete log (was $info_rc)" test $info_rc -eq 0
check "the loss is reported" grep -q "CONNECTION LOST: no heartbeat reply" <<<"$info"
check "the error state is reported" grep -q "ERROR state reported by the device" <<<"$info"
check "the time-sync loss is reported" grep -q "TIME SYNC LOST" <<<"$info"
check "one reconnect is counted" grep -q ": 1 reconnects" <<<"$info"
check "the driver logged the loss" grep -q "no heartbeat reply for 3 s" "$work/record.err"
# The outage shows as the largest gap of the point clouds, and recording went on after it.
gap_ns=$(node -e 'const j=JSON.parse(require("fs").readFileSync(0));const t=j.topics.find(t=>t.topic=="/livox/lidar");console.log(t.largest_gap_ns)' <<<"$json")
last_ns=$(node -e 'const j=JSON.parse(require("fs").readFileSync(0));const t=j.topics.find(t=>t.topic=="/livox/lidar");console.log(t.last_stamp_ns)' <<<"$json")
check "the outage is the largest gap ($gap_ns ns)" test "$gap_ns" -gt 2500000000
check "scans were recorded after the restart" test "$last_ns" -gt "$restart"
echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
