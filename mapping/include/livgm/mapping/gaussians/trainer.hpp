// SPDX-License-Identifier: MIT
// The photometric refinement of a Gaussian map (the paper's §III-B), first form: Adam on every
// parameter group with the 3DGS learning rates (the position rate decaying exponentially by
// 100× and scaled by the scene's extent), one random training frame per iteration (an epoch
// is a shuffle of all), the SH degree raised by one every shIncreaseEvery iterations, and the
// loss (1 − λ)·L1 + λ·D-SSIM (D-SSIM = 1 − SSIM, λ = 0.2), with 3DGS's structure control
// (densifier.hpp: clone, split, prune, opacity resets) within a memory budget. Seeded: a run
// repeats for a given thread count. A run can stop and go on from its TrainerState, and its map
// can grow in between (growTrainerState), as `livgm record --map` trains while it records.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/densifier.hpp"
#include "livgm/mapping/gaussians/gaussian_cloud.hpp"
#include "livgm/mapping/gaussians/keyframes.hpp"

namespace livgm::mapping::gaussians {

struct TrainOptions {
    int iterations = 3000;  // of the whole run: the schedules (learning rates, densify) follow it
    int stopAfter = 0;      // stop after this iteration, to go on later from a checkpoint (0: don't)
    uint64_t seed = 1;
    int shIncreaseEvery = 1000;
    double lambdaDssim = 0.2;
    // Weight of the depth term on frames that carry a LiDAR depth (Keyframe::depth, from
    // lidar_depth.hpp): the mean over pixels with a depth D of |Σ z·α·T − D| / D, the rendered
    // depth against the LiDAR's, relative (a near wall and a far one count alike). Transmittance
    // left counts as depth 0: where the LiDAR saw a surface the map is opaque. (Counted as at
    // the right depth instead, a map could meet the term by turning transparent.) 0: colour
    // alone, as 3DGS.
    double depthWeight = 0;
    // The paper's Table II cases choose which groups move.
    bool optimisePositions = true;
    bool optimiseShape = true;  // scales and rotations
    bool optimiseColour = true;
    bool optimiseOpacity = true;
    // 3DGS's rates (train.py / arguments): position 1.6e-4 → 1.6e-6 × extent, SH DC 2.5e-3
    // (higher bands / 20), opacity 0.05, scale 5e-3, rotation 1e-3.
    double positionLr = 1.6e-4, positionLrFinal = 1.6e-6;
    double colourLr = 2.5e-3, opacityLr = 0.05, scaleLr = 5e-3, rotationLr = 1e-3;
    // The map's background (GaussianCloud::background), set at a fresh start: this colour, or
    // the training frames' mean colour; then learnt with the map (Adam on its three values)
    // unless learnBackground is off. A fixed black one is 3DGS's default, which renders what no
    // frame covered (the sky, a view turned past the walk's) as black.
    std::optional<std::array<double, 3>> background;
    bool learnBackground = true;
    double backgroundLr = 1e-3;
    DensifyOptions densify;
    // Refine each frame's pose with the photometric gradient (the paper's Case IV): Adam per
    // frame on a left tangent step, the rotation in radians and the translation in metres per
    // step at most about these rates.
    bool refinePoses = false;
    double poseRotationLr = 2e-4, poseTranslationLr = 5e-4;
    // Training memory the map may grow to (parameters, gradients, Adam's moments); 0: none.
    size_t memoryBudgetBytes = size_t(1) << 30;
};

struct IterationStats {
    int iteration = 0;
    double loss = 0;     // (1 − λ)·L1 + λ·(1 − SSIM), L1 the mean over pixels and channels, + the depth term
    double seconds = 0;  // forward, backward and step
    size_t gaussians = 0;  // after this iteration
    size_t cloned = 0, split = 0, pruned = 0, heldBack = 0;  // by a densify round here
};

// What a run carries from one iteration to the next besides the cloud: a checkpoint holds it
// (train_checkpoint.hpp), and a run given it goes on exactly where it stopped.
struct TrainerState {
    int iteration = 0;                      // iterations done
    std::string random;                     // the generator's state (its operator<< text)
    std::vector<uint64_t> order;            // the frames still to come in this epoch
    std::vector<std::vector<float>> moments;  // Adam's two moments of every parameter group
    std::vector<CameraPose> poses;          // each frame's pose
    std::vector<std::vector<float>> poseMoments;
    std::vector<int> poseSteps;
    DensifyStats<float> screen;
    bool opacitiesReset = false;
};

// After `added` Gaussians were appended to the cloud a state was trained on (`livgm record
// --map` adds the LIO's new points while it trains): their optimiser moments and densify
// statistics start from zero, as a clone's do, and the others keep theirs.
void growTrainerState(TrainerState& state, size_t added, int shDegree);

struct TrainRun {
    std::vector<IterationStats> history;
    std::vector<CameraPose> poses;  // each frame's pose at the end: refined, with refinePoses
    // Empty, or why training stopped early: a loss or gradient that is not finite, with the
    // iteration and the parameter named. The cloud is then as the previous iteration left it.
    std::string stopped;
};

// Trains `cloud` in place on `frames` up to options.iterations; `onIteration`, when given, sees
// every iteration. With `state`, a run starts from it (iteration 0: from scratch) and leaves
// its own state there at the end, for a checkpoint.
TrainRun trainGaussians(GaussianCloud& cloud, const std::vector<Keyframe>& frames, core::WorkerPool& pool,
                        const TrainOptions& options,
                        const std::function<void(const IterationStats&)>& onIteration = {},
                        TrainerState* state = nullptr);

// PSNR of the cloud rendered at each frame against the frame (colours clamped to [0, 1]), on
// the cloud's background.
std::vector<double> framePsnr(const GaussianCloud& cloud, const std::vector<Keyframe>& frames, core::WorkerPool& pool);

// Each channel's mean over every pixel of the frames: a fresh map's background.
std::array<double, 3> meanColour(const std::vector<Keyframe>& frames);

// Sets the background a fresh map starts training from (TrainOptions::background, or the
// frames' mean colour), as trainGaussians does at iteration 1: what the map renders on before
// any training, so that a "before" figure is of the map as it starts.
void setStartingBackground(GaussianCloud& cloud, const std::vector<Keyframe>& frames, const TrainOptions& options);

// 1.1 × the largest distance of a camera centre from their mean: what 3DGS scales the position
// learning rate by.
double sceneExtent(const std::vector<Keyframe>& frames);

}  // namespace livgm::mapping::gaussians
