#!/usr/bin/env bash
# What a kill -9 of a live recording loses (issue 19, point 1): the recorder with livgm record's
# defaults (zstd, fsync after every chunk, chunks closed after at most 250 ms and written as
# soon as they are compressed) takes the full rig's streams of the README's table at their rate
# (bench/recorder_throughput --mode paced --rate-x 1), and is killed with SIGKILL at MOMENTS
# moments drawn at random (seeded) between 2 and 8 s in. Each log is repaired with
# `livgm log recover`; the loss is the kill time minus the newest message the repaired log
# holds. Prints each moment's loss, then the worst and the median.
# RATE_X below 1 gives a slower rig, whose chunks close on their age rather than their size.
# Usage: bench/kill_loss.sh BUILD_DIR OUT_DIR [MOMENTS] [SEED] [RATE_X]
set -uo pipefail
build=$1 out=$2 moments=${3:-20} seed=${4:-1} rate_x=${5:-1}
bench=$build/bench/recorder_throughput
livgm=$build/apps/livgm
mkdir -p "$out"
RANDOM=$seed
losses=()
for ((i = 1; i <= moments; i++)); do
    at_ms=$((2000 + RANDOM % 6000))
    run=$out/run_$i
    rm -rf "$run"
    "$bench" --out "$run" --compression zstd --fsync chunk --mode paced --rate-x "$rate_x" --seconds 60 >/dev/null 2>&1 &
    pid=$!
    sleep "$(awk -v ms=$at_ms 'BEGIN { printf "%.3f", ms / 1000 }')"
    kill -9 $pid
    killed_ns=$(date +%s%N)
    wait $pid 2>/dev/null
    log=$(ls "$run"/log_*.mcap | tail -1)
    "$livgm" log recover "$log" -o "$run/recovered.mcap" >"$run/recover.out" 2>&1
    newest=$("$livgm" log info --json "$run/recovered.mcap" 2>/dev/null |
        node -e "const j = JSON.parse(require('fs').readFileSync(0)); console.log(Math.max(...j.topics.map(t => t.last_stamp_ns)))")
    loss_ms=$(( (killed_ns - newest) / 1000000 ))
    losses+=("$loss_ms")
    echo "moment $i: killed after $at_ms ms, lost the last $loss_ms ms"
    rm -rf "$run"
done
sorted=$(printf '%s\n' "${losses[@]}" | sort -n)
echo "worst $(tail -1 <<<"$sorted") ms, median $(sed -n "$(( (moments + 1) / 2 ))p" <<<"$sorted") ms over $moments moments"
