#!/usr/bin/env bash
# livgm train (issue 12): on a short synthetic room session mapped by livgm lio, the
# LiDAR-initialised map trained for a few hundred iterations at 1/4 size renders the held-out
# frames (every 8th) above 22 dB, well above where it started, and writes gaussians.ply that
# livgm render reads; --case all trains the paper's four Table II setups into their own
# folders with a table; missing inputs and wrong options are exit 2 with what to do.
# Usage: train_test.sh LIVGM SOURCE_DIR WORKDIR
set -uo pipefail
livgm=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$src/tests/integration/check_lib.sh"

session=$("$livgm" sim world --rig "$src/hw/rigs/sim.yaml" --scene room --duration 10s --out "$work" 2>/dev/null | tail -1)
"$livgm" train "$session" >/dev/null 2>"$work/early.err"
rc=$?
check "training before livgm lio is exit 2 and says to run it ($(cat "$work/early.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'run livgm lio' '$work/early.err'"
"$livgm" lio "$session" >/dev/null 2>&1
"$livgm" train "$session" --iterations 300 --downscale 4 >"$work/train.out" 2>"$work/train.err"
rc=$?
check "livgm train exits 0 ($(tail -1 "$work/train.err"))" test $rc -eq 0
stats=$session/map/train_stats.json
before=$(json 'j.held_out_psnr_before_db' <"$stats")
after=$(json 'j.held_out_psnr_db' <"$stats")
echo "held-out PSNR $before dB at the start, $after dB after 300 iterations ($(json 'j.gaussians' <"$stats") Gaussians)"
check "the held-out frames render above 22 dB ($after)" holds "$after > 22"
# The start is measured as training starts it, on the frames' mean colour where no Gaussian is
# (about 20 dB here; on black, before 2026-12-25, about 10).
check "training raised the held-out PSNR by more than 5 dB ($before -> $after)" holds "$after > $before + 5"
check "gaussians.ply is a 3DGS PLY" bash -c "head -c 300 '$session/map/gaussians.ply' | grep -q 'property float f_dc_0'"
background=$(json 'j.background.join(" ")' <"$stats")
check "the map learnt its background, not 3DGS's black ($background)" holds "$(json 'j.background.every(c => c > 0.05 && c < 0.95)' <"$stats")"
check "gaussians.ply carries the background in a comment" \
    bash -c "head -c 300 '$session/map/gaussians.ply' | grep -q '^comment livgm_background [0-9.]* [0-9.]* [0-9.]*\$'"

# livgm eval map: the trained map's held-out and off-walk views against the synthetic world's
# own images, its geometry against gt/structure.ply, and a page a browser draws without errors.
"$livgm" eval map "$session" --downscale 4 --json >"$work/eval.json" 2>"$work/eval.err"
rc=$?
check "livgm eval map exits 0 ($(tail -1 "$work/eval.err"))" test $rc -eq 0
ev() { json "$1" <"$work/eval.json"; }
echo "eval map: interpolation $(ev 'j.interpolation.psnr_db') dB over $(ev 'j.interpolation.views') views, extrapolation $(ev 'j.extrapolation.psnr_db') dB over $(ev 'j.extrapolation.views'), Chamfer $(ev 'j.geometry.chamfer_m') m, F-score $(ev 'j.geometry.f_score')"
check "the held-out frames score as livgm train said ($(ev 'j.interpolation.psnr_db') vs $after dB)" \
    holds "Math.abs($(ev 'j.interpolation.psnr_db') - $after) < 0.01"
check "four off-walk views at every 4th held-out frame, each offset scored" \
    holds "$(ev 'j.extrapolation.views > 0 && j.extrapolation_by_offset.every(o => o.views === j.extrapolation.views / 4)')"
check "the off-walk views resemble the truth (PSNR $(ev 'j.extrapolation.psnr_db') dB > 15, SSIM > 0.5)" \
    holds "$(ev 'j.extrapolation.psnr_db > 15 && j.extrapolation.ssim > 0.5')"
check "the Gaussians lie on the true surfaces (Chamfer $(ev 'j.geometry.chamfer_m') m < 0.3, F-score@5cm $(ev 'j.geometry.f_score') > 0.2)" \
    holds "$(ev 'j.geometry.chamfer_m < 0.3 && j.geometry.f_score > 0.2 && j.geometry.emd_m > 0')"
check "eval map drew on the map's background ($(ev 'j.background.join(" ")') vs $background)" \
    holds "$(ev "j.background.every((c, i) => Math.abs(c - [${background// /,}][i]) < 1e-6)")"
check "report.json on disk is what --json printed" bash -c "diff -q <(node -e 'console.log(JSON.stringify(JSON.parse(require(\"fs\").readFileSync(0))))' <'$session/map/report.json') <(node -e 'console.log(JSON.stringify(JSON.parse(require(\"fs\").readFileSync(0))))' <'$work/eval.json')"
node "$src/tests/interop/open_report.mjs" "$session/map/report.html" "$work/map_report.png" >"$work/map_open.out" 2>&1
rc=$?
check "map/report.html draws in headless Chromium with no console error ($(tail -1 "$work/map_open.out"))" test $rc -eq 0
"$livgm" eval map "$work" >/dev/null 2>"$work/eval_bad.err"
rc=$?
check "eval map of a folder that is no session is exit 2 ($(cat "$work/eval_bad.err"))" test $rc -eq 2

# livgm sim render: the world's own images at any rig poses (here three of the true walk).
grep -v '^#' "$session/gt/trajectory.tum" | awk 'NR % 400 == 1' | head -3 >"$work/three.tum"
"$livgm" sim render "$session" --poses "$work/three.tum" --out "$work/truth" --downscale 2 >/dev/null 2>"$work/simrender.err"
rc=$?
check "livgm sim render exits 0 ($(cat "$work/simrender.err"))" test $rc -eq 0
check "it wrote one 320 x 256 image per pose" \
    holds "$(node -e '
      const fs = require("fs"), dir = process.argv[1], files = fs.readdirSync(dir);
      console.log(files.length === 3 && files.every((f) => { const b = fs.readFileSync(dir + "/" + f);
        return b.readUInt32BE(16) === 320 && b.readUInt32BE(20) === 256; }));' "$work/truth")"
"$livgm" sim render "$work" --poses "$work/three.tum" --out "$work/truth2" >/dev/null 2>"$work/simrender_bad.err"
rc=$?
check "sim render of a folder without a simulated session is exit 2 ($(cat "$work/simrender_bad.err"))" test $rc -eq 2

# The paper's Table II as one command: four runs side by side, each with its own outputs.
mkdir -p "$work/cases" && cp "$session/map/trajectory.tum" "$session/map/points.ply" "$work/cases/"
"$livgm" train "$session" --case all --iterations 60 --downscale 8 --out "$work/cases" >"$work/cases.out" 2>"$work/cases.err"
rc=$?
check "livgm train --case all exits 0 ($(tail -1 "$work/cases.err"))" test $rc -eq 0
table=$work/cases/cases.json
check "cases.json lists cases I, II, III and IV in order" \
    holds "'$(json 'j.cases.map(c => c.case).join()' <"$table")' === 'I,II,III,IV'"
check "cases.md has a row for each case" test "$(grep -c '^| I' "$work/cases/cases.md")" -eq 4
for c in I II III IV; do
    check "case $c wrote its map and stats" test -s "$work/cases/case_$c/gaussians.ply" -a -s "$work/cases/case_$c/train_stats.json"
done
check "case I starts from points triangulated in the camera frames ($(grep -o 'vision-only start.*' "$work/cases.err"))" \
    holds "'$(json 'j.init' <"$work/cases/case_I/train_stats.json")' === 'vision' && $(json 'j.gaussians_initial' <"$work/cases/case_I/train_stats.json") >= 1000"
check "case II keeps the LiDAR structure: positions and shapes fixed, no Gaussian added or removed" \
    holds "$(json 'j.optimise_positions || j.optimise_shape || j.refine_poses || j.gaussians !== j.gaussians_initial' <"$work/cases/case_II/train_stats.json") === false"
check "case IV refines the frames' poses (mean change $(json 'j.mean_pose_change_m' <"$work/cases/case_IV/train_stats.json") m)" \
    holds "$(json 'j.refine_poses && j.mean_pose_change_m > 0' <"$work/cases/case_IV/train_stats.json")"
check "every case trained more than 1 dB above its start ($(json 'j.cases.map(c => c.case + " " + c.held_out_psnr_before_db.toFixed(1) + " -> " + c.held_out_psnr_db.toFixed(1)).join(", ")' <"$table"))" \
    holds "$(json 'j.cases.every(c => c.held_out_psnr_db > c.held_out_psnr_before_db + 1)' <"$table")"
# Standing still, the camera has no parallax: case I has nothing to start from, and says so.
still=$("$livgm" sim world --rig "$src/hw/rigs/sim.yaml" --scene room --trajectory still --duration 3s \
    --out "$work/still" 2>/dev/null | tail -1)
"$livgm" lio "$still" >/dev/null 2>&1
"$livgm" train "$still" --case I --iterations 1 --downscale 8 >/dev/null 2>"$work/still.err"
rc=$?
check "case I on a still rig is exit 2: no parallax, no vision-only start ($(tail -1 "$work/still.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'no point for a vision-only start' '$work/still.err'"
"$livgm" train "$session" --case V >/dev/null 2>"$work/badcase.err"
rc=$?
check "an unknown --case is exit 2 ($(cat "$work/badcase.err"))" test $rc -eq 2
"$livgm" train "$session" --case IV --init lidar >/dev/null 2>"$work/both.err"
rc=$?
check "--case with --init is exit 2, the case chooses the start ($(cat "$work/both.err"))" test $rc -eq 2

"$livgm" train "$session" --init nothing >/dev/null 2>"$work/bad.err"
rc=$?
check "an unknown --init is exit 2 ($(cat "$work/bad.err"))" test $rc -eq 2
"$livgm" train "$session" --background 0.5,1.5,0 >/dev/null 2>"$work/badbg.err"
rc=$?
check "a --background outside [0, 1] is exit 2 and says what it takes ($(cat "$work/badbg.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'learn, mean or R,G,B' '$work/badbg.err'"
# The LiDAR's depth as a training term: for a LiDAR start only, and said so.
"$livgm" train "$session" --case I --depth-weight 0.1 >/dev/null 2>"$work/depthvision.err"
rc=$?
check "--depth-weight on a vision-only start is exit 2 and says why ($(cat "$work/depthvision.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'LiDAR start' '$work/depthvision.err'"
mkdir -p "$work/depth" && cp "$session/map/trajectory.tum" "$session/map/points.ply" "$work/depth/"
"$livgm" train "$session" --out "$work/depth" --iterations 20 --downscale 8 --depth-weight 0.1 >/dev/null 2>"$work/depth.err"
rc=$?
covered=$(grep -o "depth covers [0-9]* %" "$work/depth.err" | grep -o "[0-9]*")
check "a LiDAR start trains with the LiDAR's depth over most of each frame (${covered:-no} % of the pixels)" \
    holds "$rc === 0 && ${covered:-0} >= 50"
check "train_stats.json records the depth weight" holds "$(json 'j.depth_weight' <"$work/depth/train_stats.json") === 0.1"
sed 's/^cameras:.*$/cameras: []/' "$session/rig.yaml" | awk '/^cameras: \[\]/{print; skip=1; next} skip && /^[a-z]/{skip=0} !skip' >"$work/nocam.yaml"
mkdir -p "$work/nocam" && cp "$work/nocam.yaml" "$work/nocam/rig.yaml"
"$livgm" train "$work/nocam" >/dev/null 2>"$work/nocam.err"
rc=$?
check "a rig without a camera is exit 2 ($(cat "$work/nocam.err"))" test $rc -eq 2
# A run goes on from its checkpoint: --resume picks up at the iteration it stopped at.
mkdir -p "$work/resume" && cp "$session/map/trajectory.tum" "$session/map/points.ply" "$work/resume/"
"$livgm" train "$session" --out "$work/resume" --iterations 20 --downscale 8 >/dev/null 2>&1
"$livgm" train "$session" --out "$work/resume" --iterations 40 --downscale 8 --resume >/dev/null 2>"$work/resume.err"
rc=$?
check "--resume trains on from the checkpoint ($(tail -1 "$work/resume.err"))" test $rc -eq 0
check "the resumed run did iterations 21 to 40" \
    holds "$(json 'j.resumed_at_iteration === 20 && j.iterations[0].iteration === 21 && j.iterations.at(-1).iteration === 40' <"$work/resume/train_stats.json")"
"$livgm" train "$session" --out "$work/resume" --iterations 40 --downscale 8 --resume >/dev/null 2>"$work/resume_done.err"
rc=$?
check "resuming a run that is done is exit 2 ($(cat "$work/resume_done.err"))" test $rc -eq 2
cp "$work/cases/case_I/checkpoint.bin" "$work/resume/checkpoint.bin"
"$livgm" train "$session" --out "$work/resume" --iterations 60 --downscale 8 --resume >/dev/null 2>"$work/resume_other.err"
rc=$?
check "a checkpoint of another map is exit 2 ($(cat "$work/resume_other.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'belongs to a map of' '$work/resume_other.err'"

# Inputs that cannot make a map: each says what is missing, exit 2.
mkdir -p "$work/noext/map" && cp "$session/map/trajectory.tum" "$session/map/points.ply" "$work/noext/map/"
cp "$session"/*.mcap "$work/noext/" 2>/dev/null
awk '/^cameras:/{cam=1} /^[a-z]/ && !/^cameras:/{cam=0} !(cam && /extrinsic:/)' "$session/rig.yaml" >"$work/noext/rig.yaml"
"$livgm" train "$work/noext" >/dev/null 2>"$work/noext.err"
rc=$?
check "a camera without an extrinsic is exit 2 and says so ($(cat "$work/noext.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'no extrinsic' '$work/noext.err'"
mkdir -p "$work/noframes/map" && cp "$session/rig.yaml" "$work/noframes/" && cp "$session/map/trajectory.tum" "$session/map/points.ply" "$work/noframes/map/"
"$livgm" train "$work/noframes" >/dev/null 2>"$work/noframes.err"
rc=$?
check "a session without camera frames is exit 2 ($(cat "$work/noframes.err"))" test $rc -eq 2
mkdir -p "$work/away"
awk '{ if ($0 ~ /^#/) print; else { $2 += 100; print } }' "$session/map/trajectory.tum" >"$work/away/trajectory.tum"
cp "$session/map/points.ply" "$work/away/"
"$livgm" train "$session" --out "$work/away" --iterations 5 >/dev/null 2>"$work/away.err"
rc=$?
check "poses 100 m from the map are exit 2 and say why ($(cat "$work/away.err"))" \
    bash -c "test $rc -eq 2 && grep -q 'outside the map' '$work/away.err'"
finish
