// Frames against trigger edges in a recording of the simulated rig, judged by what the simulated
// rig knows and the matcher does not: the camera exposes on the rig clock's grid of the trigger
// period, and the injected faults (`sync.fake_faults`) leave their marks in /sync/trigger: a real
// edge has its planned grid time as raw time and is the first record with it, a duplicate
// repeats that raw time, a spurious edge has an off-grid raw time, and a lost edge leaves its
// grid time without a record. A frame's exposure in rig time is its device time, or, for a
// camera with a clock of its own (`simulator.clock`), that clock's inverse from the truth given
// here. Each frame must carry the sequence and time of the real edge at its grid time, or be flagged
// unmatched when that edge's record was lost or the frame is off the grid (the fake's own first
// frame of an acquisition). Decoded with the third-party reader and the log's own schemas.
// Prints one JSON line; exits 1 if any frame has another frame's edge.
//   node trigger_truth.mjs FILE PERIOD_MS [POWER_ON_NS DRIFT_PPM OFFSET_MS]
import { forEachMessage } from "./mcap_records.mjs";
import { simulatedClock } from "./sim_clock.mjs";

const [file, periodMs, powerOn = "0", driftPpm = "0", offsetMs = "0"] = process.argv.slice(2);
const period = BigInt(Math.round(Number(periodMs) * 1e6));
const onGrid = 10_000_000n;  // a frame within 10 ms of a grid time was exposed by its edge
const rigOf = powerOn !== "0" ? simulatedClock(powerOn, driftPpm, offsetMs).rigOf : (device) => device;

const edges = [];
const frames = [];
await forEachMessage(file, ["/sync/trigger", "/camera/frame_info"], (topic, m) => {
  if (topic === "/camera/frame_info") frames.push(m);
  else if (m.line === "camera_trigger" && m.edge === 1) edges.push(m);
});

const stampOf = (m) => BigInt(m.header.stamp.sec) * 1_000_000_000n + BigInt(m.header.stamp.nanosec);
// The real edge of each grid time: the first record planned there.
const real = new Map();
const edgeStamp = new Map();  // sequence -> the edge's rig time
let duplicates = 0, spurious = 0;
for (const e of edges) {
  const raw = BigInt(e.raw_time_ns);
  if (raw % period !== 0n) { ++spurious; continue; }
  if (real.has(raw)) { ++duplicates; continue; }
  real.set(raw, e.sequence);
  edgeStamp.set(e.sequence, stampOf(e));
}
const grid = [...real.keys()].sort((a, b) => (a < b ? -1 : 1));
let lost = 0;
for (let t = grid[0]; grid.length && t <= grid.at(-1); t += period) if (!real.has(t)) ++lost;

const counts = { frames: frames.length, edges: edges.length, real_edges: real.size, lost, duplicates, spurious,
  right: 0, flagged_lost_edge: 0, flagged_off_grid: 0, wrong: 0, flagged_wrong: 0 };
const wrong = [];
for (const f of frames) {
  const exposure = rigOf(BigInt(f.device_time_ns));
  const at = ((exposure + period / 2n) / period) * period;
  const off = exposure - at < 0n ? at - exposure : exposure - at;
  const own = off <= onGrid ? real.get(at) : undefined;
  if (own === undefined) {
    // No edge of its own on record: it must be flagged, not given a neighbour's.
    if (f.trigger_matched) { ++counts.wrong; wrong.push({ frame: f.frame_id, took: f.trigger_sequence, own: null }); }
    else if (off <= onGrid) ++counts.flagged_lost_edge;
    else ++counts.flagged_off_grid;
  } else if (f.trigger_matched && f.trigger_sequence === own && stampOf(f) === edgeStamp.get(own)) {
    ++counts.right;
  } else if (f.trigger_matched) {
    ++counts.wrong;
    wrong.push({ frame: f.frame_id, took: f.trigger_sequence, own });
  } else {
    ++counts.flagged_wrong;  // it had an edge and was left without it: counted, not a mismatch
  }
}
console.log(JSON.stringify({ ...counts, first_wrong: wrong.slice(0, 5) }));
process.exit(counts.wrong === 0 ? 0 : 1);
