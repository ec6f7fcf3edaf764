#!/usr/bin/env bash
# livgm record when the world goes wrong, on the simulated rig:
#  - split files: each a complete MCAP, sequence numbers unbroken across them (@mcap/core);
#  - kill -9 at three moments: log recover gives a valid, indexed MCAP with every message of
#    every complete chunk, and at most about the last second (the open chunk) is lost;
#  - a full disk (a 24 MB tmpfs) and the free-space guard (a 64 MB tmpfs): the recording
#    stops cleanly, the file is complete, session.json and the exit code say why.
# Usage: record_faults.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rig=$src/hw/rigs/sim.yaml
check_mcap=$src/tests/interop/check_mcap.mjs
rm -rf "$work" && mkdir -p "$work"
failures=0 pass=0
check() { if "${@:2}"; then pass=$((pass + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi; }
json() { node -e "const j=JSON.parse(require('fs').readFileSync(0)); console.log($1)"; }

echo "== split by size"
"$livgm" record --rig "$rig" --duration 7s --split-size 9MB --out "$work/split" >"$work/split.out" 2>"$work/split.err"
rc=$?  # taken before the message's $(...) would reset it
check "a split recording exits 0 ($(tail -1 "$work/split.err"))" test $rc -eq 0
mapfile -t files < <(ls "$work"/split/*/log_*.mcap)
check "a 7 s session at 9 MB per file makes at least 3 files (${#files[@]})" test "${#files[@]}" -ge 3
for f in "${files[@]}"; do
    check "$(basename "$f") is a complete MCAP on its own" node "$check_mcap" "$f" --expect-metadata rig,calibration,software >/dev/null
done
check "sequence numbers run unbroken across the files" node "$src/tests/interop/check_continuity.mjs" "${files[@]}"
listed=$(json 'j.logs.join(" ")' <"$work"/split/*/session.json)
check "session.json lists the files ($listed)" test "$listed" = "$(cd "$(dirname "${files[0]}")" && ls log_*.mcap | tr '\n' ' ' | sed 's/ $//')"

echo "== SIGINT and SIGTERM"
for sig in INT TERM; do
    out=$work/sig_$sig
    "$livgm" record --rig "$rig" --out "$out" >/dev/null 2>"$out.err" &
    pid=$!
    sleep 3
    kill -$sig $pid
    wait $pid
    rc=$?
    check "SIG$sig ends the recording with exit 0 ($rc)" test $rc -eq 0
    log=$(ls "$out"/*/log_000.mcap)
    check "after SIG$sig the log is complete" bash -c "'$livgm' log info '$log' | grep -q 'health: complete'"
    check "after SIG$sig session.json names the signal" grep -q '"stop_reason": "signal' "$(dirname "$log")/session.json"
done

echo "== kill -9"
for delay in 2.6 3.9 5.3; do
    out=$work/kill_$delay
    mkdir -p "$out"
    "$livgm" record --rig "$rig" --out "$out" >/dev/null 2>"$out/err" &
    pid=$!
    sleep "$delay"
    kill -9 $pid
    killed_ns=$(date +%s%N)
    wait $pid 2>/dev/null
    log=$(ls "$out"/*/log_000.mcap)
    readable=$("$livgm" log info --json "$log" 2>/dev/null | json 'j.messages')
    "$livgm" log recover "$log" -o "$out/recovered.mcap" >"$out/recover.out" 2>&1
    check "kill -9 after ${delay} s: log recover exits 0" test $? -eq 0
    if node "$check_mcap" "$out/recovered.mcap" --expect-metadata rig,calibration,software >"$out/check.json" 2>"$out/check.err"; then
        got=$(json 'j.messages' <"$out/check.json")
        check "kill -9 after ${delay} s: every message of the complete chunks is back ($got of $readable)" test "$got" -eq "$readable"
        last_ns=$("$livgm" log info --json "$out/recovered.mcap" | json 'j.topics.find(t => t.topic === "/imu/data").last_stamp_ns')
        lost_ms=$(( (killed_ns - last_ns) / 1000000 ))
        # 250 ms chunks written once compressed: bench/kill_loss.sh finds at most 0.3 s; the
        # bound leaves room for a loaded test machine.
        check "kill -9 after ${delay} s: at most the last ~0.5 s is lost (${lost_ms} ms)" test "$lost_ms" -le 800
    else
        check "kill -9 after ${delay} s: the recovered file reads in @mcap/core ($(cat "$out/check.err"))" false
    fi
done

echo "== the LIO while recording"
# 10 s: the driver finds the simulated Avia by its broadcast, once a second as the device sends
# it, so the first scan comes 1.6-2.6 s in (whether the first broadcast came before the driver
# listened is a race), and the LIO then waits 2 s for a still moment the walk no longer has;
# 8 s left 34-44 poses.
"$livgm" record --rig "$rig" --duration 10s --out "$work/lio" --lio >/dev/null 2>"$work/lio.err"
rc=$?
check "record --lio exits 0 ($(tail -1 "$work/lio.err"))" test $rc -eq 0
session=$(ls -d "$work"/lio/*/)
live_poses=$(grep -vc '^#' "$session/map/trajectory.tum")
check "the live LIO wrote a trajectory ($live_poses poses) and planes" bash -c "[[ $live_poses -ge 40 && -s '$session/map/voxel_planes.ply' ]]"
# The same code offline on the log it recorded: the same poses, to within noise.
"$livgm" lio "$session" --out "$work/lio_offline" >/dev/null 2>&1
offline=$("$livgm" eval traj --gt "$session/map/trajectory.tum" --est "$work/lio_offline/trajectory.tum" --json)
differs=$(node -e "console.log(JSON.parse(process.argv[1]).unaligned_max_m)" "$offline")
check "offline livgm lio on the recorded log agrees with the live run (max $differs m apart)" \
    node -e "process.exit(Number(process.argv[1]) < 0.01 ? 0 : 1)" "$differs"

echo "== on a terminal"
# script(1) (util-linux, always on Debian) runs the recording on a pseudo-terminal.
script -qec "stty cols 300; '$livgm' record --rig '$rig' --duration 3s --out '$work/tty'" /dev/null >"$work/tty.log" 2>&1
check "on a terminal the status line is redrawn in place" grep -qaP '\r\e\[K00:00:0[1-3] .*/imu/data [0-9.]+/s.*drops 0.*disk .* left.*log_000.mcap' "$work/tty.log"
"$livgm" record --rig "$rig" --duration 3s --out "$work/notty" --status-every 1s >/dev/null 2>"$work/notty.err"
check "off a terminal it is logged every --status-every" test "$(grep -c 'info status: 00:00:0' "$work/notty.err")" -ge 2

echo "== under systemd (Type=notify, WatchdogSec=1)"
sock=$work/notify.sock
python3 - "$sock" "$work/notify.log" <<'PY' &
import socket, sys
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(sys.argv[1])
s.settimeout(10)
with open(sys.argv[2], "w") as log:
    try:
        while True:
            text = s.recv(65536).decode()
            log.write(text.replace("\n", " ") + "\n")
            log.flush()
            if "STOPPING=1" in text:
                break
    except socket.timeout:
        pass
PY
listener=$!
for _ in $(seq 50); do [[ -S $sock ]] && break; sleep 0.1; done
NOTIFY_SOCKET=$sock WATCHDOG_USEC=1000000 "$livgm" record --rig "$rig" --duration 4s --out "$work/notify" >/dev/null 2>"$work/notify.err"
check "the service run exits 0" test $? -eq 0
wait $listener
check "READY=1 comes first" bash -c "head -1 '$work/notify.log' | grep -q READY=1"
pings=$(grep -c "^WATCHDOG=1" "$work/notify.log")
check "WATCHDOG=1 about every 0.5 s ($pings in 4 s)" test "$pings" -ge 6
check "STATUS carries the live status line" grep -q "^STATUS=.*/imu/data.*disk .* left" "$work/notify.log"
check "STOPPING=1 comes last, with the reason" bash -c "tail -1 '$work/notify.log' | grep -q 'STOPPING=1 STATUS=duration reached'"

echo "== full disk and free-space guard"
# A small filesystem of our own: a tmpfs in a private mount namespace (root, or CAP_SYS_ADMIN).
if ! unshare -m true 2>/dev/null || ! unshare -m sh -c "mount -t tmpfs -o size=1m tmpfs '$work'" 2>/dev/null; then
    echo "cannot mount a tmpfs here (needs root): the full-disk cases are covered by the recorder unit tests' injected ENOSPC only"
    echo "$pass passed, $failures failed"
    [[ $failures -eq 0 ]] || exit 1
    exit 77
fi
small_disk_run() {  # NAME SIZE ARGS...: records onto a tmpfs of SIZE, copies the session out
    local name=$1 size=$2
    shift 2
    mkdir -p "$work/$name/disk" "$work/$name/copy"
    unshare -m bash -c '
        mount -t tmpfs -o size="$1" tmpfs "$2/disk" || exit 99
        "$3" record --rig "$4" --duration 30s --out "$2/disk" "${@:5}" >"$2/out" 2>"$2/err"
        echo $? >"$2/rc"
        cp -r "$2"/disk/* "$2/copy/"' _ "$size" "$work/$name" "$livgm" "$rig" "$@"
}
small_disk_run full 24m --min-free 0 --compression none
check "a full disk ends the recording with exit 1 ($(cat "$work/full/rc"))" test "$(cat "$work/full/rc")" = 1
check "stderr says the disk is full" grep -q "No space left on device (the disk is full" "$work/full/err"
session=$(ls -d "$work"/full/copy/*/)
check "session.json says why it stopped" bash -c "grep -q '\"stop_reason\": \"error: recorder: writing .*No space left on device' '$session/session.json'"
check "the log on the full disk is complete" bash -c "'$livgm' log info '$session/log_000.mcap' | grep -q 'health: complete'"
check "the log on the full disk reads in @mcap/core" node "$check_mcap" "$session/log_000.mcap" >/dev/null

small_disk_run guard 64m --min-free 40MB --compression none
check "the free-space guard ends the recording with exit 1 ($(cat "$work/guard/rc"))" test "$(cat "$work/guard/rc")" = 1
session=$(ls -d "$work"/guard/copy/*/)
check "session.json names the guard" bash -c "grep -q 'stop_reason.*below the 40 MB minimum' '$session/session.json'"
check "the log stopped by the guard is complete" bash -c "'$livgm' log info '$session/log_000.mcap' | grep -q 'health: complete'"
written=$(json 'j.recorder.messages_written' <"$session/session.json")
check "the guard left a log with data ($written messages)" test "$written" -gt 100
echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
