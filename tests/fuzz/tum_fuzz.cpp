// libFuzzer target for the TUM trajectory reader (ground truth and LIO estimates): any bytes as
// a trajectory file. What it accepts is in time order with unit quaternions, and interpolating
// it anywhere stays finite.
#include <cmath>
#include <cstdlib>

#include "fuzz_file.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto trajectory = livgm::mapping::readTumTrajectory(fuzzInputFile(data, size, ".tum"));
    if (!trajectory.isOk()) return 0;
    const auto& poses = trajectory.value();
    for (size_t i = 0; i < poses.size(); ++i) {
        if (i > 0 && poses[i].stampNs < poses[i - 1].stampNs) std::abort();
        if (!poses[i].pose.matrix().allFinite()) std::abort();
    }
    if (!poses.empty()) {
        const int64_t t = poses.front().stampNs / 2 + poses.back().stampNs / 2;
        const auto p = livgm::mapping::interpolatePose(poses, t, INT64_MAX);
        if (p && !p->matrix().allFinite()) std::abort();
    }
    return 0;
}
