#!/usr/bin/env bash
# The paper's Table II on 60 s synthetic sessions (issue 12, point 6): for each scene, a 60 s
# handheld walk of the camera rig (hw/rigs/sim.yaml), `livgm lio`, `livgm train --case all`
# and `livgm eval map` on each case. Prints each case's interpolation and extrapolation PSNR,
# Chamfer distance, Gaussians and training time, then the issue's targets: Case IV at least
# 2 dB above Case I in extrapolation PSNR and 30 % below it in Chamfer distance, interpolation
# at least 25 dB, training within 15 minutes. Sessions and maps already in OUT are reused.
# Usage: bench/map_cases.sh BUILD OUT [SEED [ITERATIONS [DOWNSCALE [SCENES...]]]]
set -uo pipefail
build=$1 out=$2 seed=${3:-1} iterations=${4:-3000} downscale=${5:-2}
shift $(($# < 5 ? $# : 5))
scenes=("$@")
[[ ${#scenes[@]} -eq 0 ]] && scenes=(room courtyard)
src=$(cd "$(dirname "$0")/.." && pwd)
livgm=$build/apps/livgm
source "$src/tests/integration/check_lib.sh"
mkdir -p "$out"

for scene in "${scenes[@]}"; do
    dir=$out/$scene-$seed
    session=$(ls -d "$dir"/*/ 2>/dev/null | head -1)
    if [[ -z $session ]]; then
        "$livgm" sim world --scene "$scene" --rig "$src/hw/rigs/sim.yaml" --trajectory handheld_walk \
            --duration 60s --seed "$seed" --out "$dir" >/dev/null 2>"$dir.gen.err"
        session=$(ls -d "$dir"/*/ | head -1)
    fi
    session=${session%/}
    [[ -f $session/map/trajectory.tum ]] || "$livgm" lio "$session" >/dev/null 2>"$dir.lio.err"
    if [[ ! -f $session/map/cases.json ]]; then
        start=$(date +%s)
        "$livgm" train "$session" --case all --iterations "$iterations" --downscale "$downscale" \
            >/dev/null 2>"$dir.train.err"
        echo "$scene: the four cases trained in $(($(date +%s) - start)) s"
    fi
    for c in I II III IV; do
        "$livgm" eval map "$session" --map "$session/map/case_$c" --downscale "$downscale" --json \
            >"$dir.eval_$c.json" 2>"$dir.eval_$c.err"
    done
    echo "$scene (seed $seed, $iterations iterations at 1/$downscale):"
    # The off-walk views by offset too: a sideways or upward step needs the right depths (the
    # parallax), a pure turn needs none but shows what no training frame saw at the image edge.
    printf '  %-4s %10s %10s %10s %9s %8s %9s   %s\n' case interp extrap SSIM Chamfer F@5cm "train s" \
        "extrap by offset: sideways, up, 15 deg left, 15 deg right"
    for c in I II III IV; do
        e=$dir.eval_$c.json t=$session/map/case_$c/train_stats.json
        printf '  %-4s %7.2f dB %7.2f dB %10.3f %7.3f m %8.3f %9.0f   %s\n' "$c" \
            "$(json 'j.interpolation.psnr_db' <"$e")" "$(json 'j.extrapolation.psnr_db' <"$e")" \
            "$(json 'j.extrapolation.ssim' <"$e")" "$(json 'j.geometry.chamfer_m' <"$e")" \
            "$(json 'j.geometry.f_score' <"$e")" "$(json 'j.training_seconds' <"$t")" \
            "$(json "j.extrapolation_by_offset.map(o => o.psnr_db.toFixed(2)).join(' / ')" <"$e")"
    done
    i1=$(json 'j.extrapolation.psnr_db' <"$dir.eval_I.json") i4=$(json 'j.extrapolation.psnr_db' <"$dir.eval_IV.json")
    c1=$(json 'j.geometry.chamfer_m' <"$dir.eval_I.json") c4=$(json 'j.geometry.chamfer_m' <"$dir.eval_IV.json")
    p4=$(json 'j.interpolation.psnr_db' <"$dir.eval_IV.json")
    t4=$(json 'j.training_seconds' <"$session/map/case_IV/train_stats.json")
    check "$scene: case IV extrapolates at least 2 dB above case I ($i4 vs $i1 dB)" holds "$i4 >= $i1 + 2"
    check "$scene: case IV's Chamfer distance is at least 30 % below case I's ($c4 vs $c1 m)" holds "$c4 <= 0.7 * $c1"
    check "$scene: case IV interpolates at 25 dB or more ($p4 dB)" holds "$p4 >= 25"
    check "$scene: case IV trains within 15 minutes ($t4 s)" holds "$t4 <= 900"
done
finish
