// SPDX-License-Identifier: MIT
// The paper's Table II ablation as named training setups: which start the map takes and which
// parameter groups the photometric refinement may move.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace livgm::apps {

struct TrainCase {
    std::string name;         // I, II, III, IV
    std::string init;         // lidar or vision (structure from motion's points)
    bool positions = true;    // Gaussian means (and with them structure control)
    bool shape = true;        // scales and rotations
    bool refinePoses = false;
    const char* description = "";
};

// Case I: the 3D-GS baseline (a vision-only start, everything optimised). Case II: the LiDAR
// start with its structure fixed (colour and opacity only). Case III: the LiDAR start with
// positions optimised. Case IV: positions, rotations and scales, and the frames' poses.
const std::vector<TrainCase>& paperCases();
std::optional<TrainCase> trainCaseNamed(const std::string& name);

}  // namespace livgm::apps
