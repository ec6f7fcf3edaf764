#!/usr/bin/env bash
# Recorder throughput against the disk it writes to, in one run (issue 5, point 1):
#  1. the recorder at full speed (bench/recorder_throughput --mode max) with none, lz4, zstd;
#  2. dd conv=fsync writing the same number of bytes to the same filesystem: the baseline;
#     the ratio recorder MB/s / dd MB/s is the figure (target: at least 0.8 with none);
#  3. the full rig's streams paced at RATE_X times their rate for PACED_SECONDS per compression:
#     drops, CPU and peak memory (target: no drops at 3x);
#  4. optionally (SUSTAIN_X) one long paced run with none at a lower multiple.
# Usage: bench/recorder_throughput.sh BUILD_DIR OUT_DIR [MAX_SECONDS PACED_SECONDS RATE_X SUSTAIN_X SUSTAIN_SECONDS]
set -euo pipefail
build=$1 out=$2
max_s=${3:-20} paced_s=${4:-300} rate_x=${5:-3} sustain_x=${6:-0} sustain_s=${7:-300}
bench=$build/bench/recorder_throughput
mkdir -p "$out"
field() { node -e "console.log(JSON.parse(process.argv[1]).$2)" "$1"; }

echo "filesystem: $(df -h --output=source,fstype,avail "$out" | tail -1)"
declare -A max_mb
for c in none lz4 zstd; do
    r=$("$bench" --out "$out/rec" --compression "$c" --mode max --seconds "$max_s")
    echo "$r"
    max_mb[$c]=$(field "$r" file_mb_s)
    [[ $c == none ]] && bytes=$(field "$r" file_bytes)
done
# dd: the same bytes, 4 MiB blocks, fsync at the end (a plain, optimal sequential write).
count=$(( bytes / 4194304 ))
dd_line=$(dd if=/dev/zero of="$out/dd.bin" bs=4M count="$count" conv=fsync 2>&1 | tail -1)
rm -f "$out/dd.bin"
dd_mb=$(awk -v l="$dd_line" 'BEGIN { split(l, f, ", "); split(f[1], b, " "); split(f[3], t, " "); printf "%.1f", b[1] / t[1] / 1e6 }')
echo "dd conv=fsync: $dd_line -> $dd_mb MB/s"
for c in none lz4 zstd; do
    awk -v c="$c" -v r="${max_mb[$c]}" -v d="$dd_mb" 'BEGIN { printf "ratio %s: recorder %.1f MB/s on disk / dd %.1f MB/s = %.2f\n", c, r, d, r / d }'
done
for c in none lz4 zstd; do
    "$bench" --out "$out/rec" --compression "$c" --mode paced --rate-x "$rate_x" --seconds "$paced_s"
done
if [[ $sustain_x != 0 ]]; then
    "$bench" --out "$out/rec" --compression none --mode paced --rate-x "$sustain_x" --seconds "$sustain_s"
fi
