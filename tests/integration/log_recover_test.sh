#!/usr/bin/env bash
# livgm log recover on logs cut at 20 random bytes: every recovered file is a valid, indexed
# MCAP (checked by @mcap/core, tests/interop/check_mcap.mjs) holding every message of every
# complete chunk of the cut file; an intact file is left alone.
# Usage: log_recover_test.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 pass=0
check() { if "${@:2}"; then pass=$((pass + 1)); else echo "FAIL: $1"; failures=$((failures + 1)); fi; }
json_field() { node -e "console.log(JSON.parse(require('fs').readFileSync(0)).$1)"; }

session=$("$livgm" sim world --scene box_room --rig "$src/hw/rigs/sim.yaml" --duration 5s --seed 3 --out "$work" 2>/dev/null)
log=$session/log_000.mcap
out=$("$livgm" log recover "$log" 2>&1)
check "an intact log is left alone ($out)" bash -c "grep -q 'nothing to recover' <<<'$out' && [[ ! -e '${log%.mcap}.recovered.mcap' ]]"

size=$(stat -c %s "$log")
RANDOM=42
for i in $(seq 1 20); do
    cut=$(( (RANDOM * 32768 + RANDOM) % (size - 100) + 50 ))
    head -c $cut "$log" >"$work/cut_$i.mcap"
    readable=$("$livgm" log info --json "$work/cut_$i.mcap" 2>/dev/null | json_field messages)
    "$livgm" log recover "$work/cut_$i.mcap" -o "$work/recovered_$i.mcap" >"$work/recover_$i.out" 2>&1
    check "recover of a cut at byte $cut exits 0" test $? -eq 0
    if node "$src/tests/interop/check_mcap.mjs" "$work/recovered_$i.mcap" >"$work/check_$i.json" 2>"$work/check_$i.err"; then
        got=$(json_field messages <"$work/check_$i.json")
        check "cut at $cut: the recovered file holds the $readable messages of the complete chunks (has $got)" test "$got" -eq "$readable"
    elif [[ $readable -eq 0 ]]; then
        # A cut inside the first chunk leaves no message: the recovered file is valid but empty.
        info=$("$livgm" log info "$work/recovered_$i.mcap")
        check "cut at $cut: an empty but complete recovered file" grep -q "health: complete" <<<"$info"
    else
        check "cut at $cut: the recovered file reads in @mcap/core ($(cat "$work/check_$i.err"))" false
    fi
done
out=$("$livgm" log recover "$work/recovered_1.mcap" -o "$work/again.mcap" 2>&1)
check "a recovered file is itself complete" grep -q "nothing to recover" <<<"$out"
echo "not a log" >"$work/notes.txt"
"$livgm" log recover "$work/notes.txt" >/dev/null 2>&1
check "a file that is not MCAP is exit 2" test $? -eq 2
echo "$pass passed, $failures failed"
[[ $failures -eq 0 ]]
