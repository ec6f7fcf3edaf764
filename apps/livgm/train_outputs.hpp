// SPDX-License-Identifier: MIT
// What `livgm train` and `livgm record --map` leave in a map folder: gaussians.ply (the
// standard 3DGS PLY), checkpoint.bin (`livgm train --resume` goes on from it), three held-out
// views beside their frames (renders/, the report shows them) and train_stats.json.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "livgm/core/json_writer.hpp"
#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/trainer.hpp"

namespace livgm::apps {

struct TrainedMap {
    const mapping::gaussians::GaussianCloud& cloud;
    const mapping::gaussians::TrainerState& state;
    const std::vector<mapping::gaussians::Keyframe>& heldOut;
    const std::vector<double>& heldOutPsnr;  // per held-out frame, after training
    const std::vector<mapping::gaussians::IterationStats>& history;
};

// "background": [r, g, b], the map's colour where no Gaussian is, into an open JSON object:
// train_stats.json and eval map's report.json both say what their renders were drawn on.
void writeBackgroundField(core::JsonWriter& j, const mapping::gaussians::GaussianCloud& cloud);

// The mean of per-frame figures (the held-out PSNR of each frame); 0 for none.
double meanOf(const std::vector<double>& perFrame);

// Writes the four into `dir`. train_stats.json holds `runFields` (what the run was: its
// case, counts, times) followed by the renders, the held-out PSNR of each frame and the
// iterations.
core::Status writeTrainedMap(const std::string& dir, const TrainedMap& map,
                             const std::function<void(core::JsonWriter&)>& runFields, core::WorkerPool& pool);

}  // namespace livgm::apps
