#!/usr/bin/env bash
# The software trigger's timing on this machine (issue 14, point 7): each rising edge's measured
# time minus its schedule at 30 Hz, p50/p99/max, for SECONDS per case:
#   with SCHED_FIFO and without, each idle and with the recorder writing the full rig's streams
#   (bench/recorder_throughput --mode paced --rate-x 1, zstd) beside it,
#   and, for a minute, the generator without its spin before each edge (timer wake-up only),
#   and with the recorder beside it again, the generator on a core of its own (sync.cpu).
# The baseline is the same generator at normal priority in the same run; the aim is p99 <= 50 us.
# Usage: bench/trigger_jitter.sh BUILD_DIR OUT_DIR [SECONDS]   (the issue's figure: 600)
set -euo pipefail
build=$1 out=$2 seconds=${3:-600}
jitter=$build/bench/trigger_jitter
mkdir -p "$out"
run() { "$jitter" --seconds "$seconds" --rate 30 "$@" 2>/dev/null; }

echo "machine: $(nproc) cores, $(uname -r); $seconds s per case"
run --priority 80 --label "idle, fifo, spin 500 us"
run --priority 0 --label "idle, normal, spin 500 us"
# Without the spin, for what the timer alone gives (a minute is enough to see it).
"$jitter" --seconds 60 --rate 30 --priority 80 --spin-us 0 --label "idle, fifo, no spin, 60 s" 2>/dev/null
load() {  # [CPUS]: the recorder kept to these CPUs
    ${1:+taskset -c $1} "$build/bench/recorder_throughput" --out "$out/rec" --compression zstd --mode paced --rate-x 1 \
        --seconds $((seconds + 10)) >"$out/recorder.json" 2>/dev/null &
    recorder=$!
    sleep 3
}
load
run --priority 80 --label "recorder, fifo, spin 500 us"
wait $recorder
load
run --priority 0 --label "recorder, normal, spin 500 us"
wait $recorder
echo "recorder beside it: $(cat "$out/recorder.json")"
# The generator on a core of its own (sync.cpu), the recorder on the others.
last=$(($(nproc) - 1))
if [[ $last -ge 1 ]]; then
    load "0-$((last - 1))"
    run --priority 80 --cpu $last --label "recorder, fifo, own cpu $last"
    wait $recorder
    echo "recorder on the other cores: $(cat "$out/recorder.json")"
fi
rm -rf "$out/rec"
