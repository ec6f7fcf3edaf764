// SPDX-License-Identifier: MIT
// The GenICam file the simulated MV-CA013 serves: Aravis's fake camera's own file, with what
// the real camera has and the fake's file lacks, so that the driver finds the same features:
// - the GigE Vision timestamp latch (GevTimestampControlLatch, GevTimestampValue,
//   GevTimestampTickFrequency) on the bootstrap registers that the standard puts them at;
// - for a rig that triggers on Line0, TriggerSource's Line0 moved onto the value the fake
//   treats as its software trigger (and Software off it), so that the simulator can fire it.
// The fake keeps its registers as plain memory: SimGigeCamera serves the latch itself.
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::drivers::sim {

// The GigE Vision bootstrap registers of the timestamp (GigE Vision 2.0, table 28-1).
constexpr uint32_t kTimestampTickFrequencyRegister = 0x093c;  // 64 bits, high word first
constexpr uint32_t kTimestampControlRegister = 0x0944;        // bit 1: latch
constexpr uint32_t kTimestampControlLatch = 2;
constexpr uint32_t kTimestampValueRegister = 0x0948;          // 64 bits, high word first

// The file's text for the fake camera of this serial number, or an error when the fake's own
// file is not the one these changes were written against.
core::Result<std::string> simulatedCameraGenicam(const std::string& serial, bool bridgeLine0);

// Writes it to a temporary file for arv_gv_fake_camera_new_full; returns its path.
core::Result<std::string> writeSimulatedCameraGenicam(const std::string& serial, bool bridgeLine0);

}  // namespace livgm::drivers::sim
