// SPDX-License-Identifier: MIT
#include "train_cases.hpp"

namespace livgm::apps {

const std::vector<TrainCase>& paperCases() {
    static const std::vector<TrainCase> cases = {
        {"I", "vision", true, true, false, "3D-GS baseline: vision-only start, everything optimised"},
        {"II", "lidar", false, false, false, "LiDAR start, structure fixed: colour and opacity only"},
        {"III", "lidar", true, false, false, "LiDAR start, positions optimised"},
        {"IV", "lidar", true, true, true, "LiDAR start, positions, rotations, scales and frame poses"},
    };
    return cases;
}

std::optional<TrainCase> trainCaseNamed(const std::string& name) {
    for (const auto& c : paperCases())
        if (c.name == name) return c;
    return std::nullopt;
}

}  // namespace livgm::apps
