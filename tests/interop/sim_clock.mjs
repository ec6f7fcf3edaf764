// A simulated device's own clock (`simulator.clock` in a rig file), as the simulator defines it:
// device = (rig − power-on) × (1 + drift) + offset, with the power-on that the device reports in
// session.json. The truth that the sync service's clock models are held against.
export function simulatedClock(powerOnNs, driftPpm, offsetMs) {
  const rate = 1_000_000_000n + BigInt(Math.round(Number(driftPpm) * 1000));  // (1 + drift) × 1e9
  const offset = BigInt(Math.round(Number(offsetMs) * 1e6));
  return {
    // The rig time of a device time (BigInt nanoseconds).
    rigOf: (deviceNs) => BigInt(powerOnNs) + ((deviceNs - offset) * 1_000_000_000n) / rate,
    // How much faster rig time runs than the device's, in ppm: the estimate's drift_ppm.
    driftPpm: (1 / (1 + Number(driftPpm) * 1e-6) - 1) * 1e6,
  };
}
