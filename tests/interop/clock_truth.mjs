// The sync service's last estimate of one device clock (/sync/status) against the truth of a
// simulated device's clock: device = (rig − power-on) × (1 + drift) + offset. Decoded with the
// third-party reader and the log's own schema. Prints one JSON line: the estimate's offset
// error at its reference (µs) and drift error (ppm).
//   node clock_truth.mjs FILE CLOCK POWER_ON_NS DRIFT_PPM OFFSET_MS
import { forEachMessage } from "./mcap_records.mjs";
import { simulatedClock } from "./sim_clock.mjs";

const [file, name, powerOn, driftPpm, offsetMs] = process.argv.slice(2);
let last;
await forEachMessage(file, ["/sync/status"], (_, status) => {
  const clock = status.clocks.find((c) => c.name === name);
  if (clock?.valid) last = clock;
});
if (!last) {
  console.log(JSON.stringify({ clock: name, valid: false }));
  process.exit(1);
}
// The estimate: rig(d) = d + offset_ns + (d − reference) × drift_ppm × 1e-6.
const truth = simulatedClock(powerOn, driftPpm, offsetMs);
const reference = BigInt(last.reference_device_ns);
const offsetError = Number(reference + BigInt(last.offset_ns) - truth.rigOf(reference)) / 1000;
const truthDrift = truth.driftPpm;
console.log(JSON.stringify({
  clock: name, pairs: Number(last.pairs), outliers: Number(last.outliers), uncertainty_us: last.uncertainty_ns / 1000,
  offset_error_us: offsetError, drift_ppm: last.drift_ppm, truth_drift_ppm: truthDrift,
  drift_error_ppm: last.drift_ppm - truthDrift,
}));
