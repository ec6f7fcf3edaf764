// SPDX-License-Identifier: MIT
// The Gaussian map trained while recording (`livgm record --lio --map`). The camera's frames
// come off the bus and are decoded as they arrive; once the live LIO's trajectory has passed a
// frame's stamp the frame is posed and joins the training frames (every holdOutEvery-th is
// held out, for the PSNR), and the points the LIO kept since the last look join the map as
// Gaussians, shaped by their planes and coloured from the latest frames. Training runs on its
// own thread at the lowest CPU priority, in short runs of iterations, and only while its time
// (training and growing the map) stays within `budget` seconds per second of recorded data: it falls behind the recording
// rather than slow it, and it empties its bus queue between runs, so it drops nothing. At the
// end it writes what `livgm train` writes (train_outputs.hpp) into SESSION/map.
#pragma once

#include <atomic>
#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "live_lio.hpp"
#include "livgm/core/bus.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/mapping/gaussians/trainer.hpp"

namespace livgm::apps {

struct LiveMapOptions {
    double budget = 0.5;    // seconds of training per second of recorded data
    int iterations = 3000;  // the schedule's length (learning rates, densify window) and the cap
    int downscale = 2;
    int holdOutEvery = 8;
    // Training frames kept in memory (about 1 MB each at 320 × 256); past it every other one is
    // let go, so a long recording keeps frames from all of it. The held-out ones: an eighth.
    size_t maxFrames = 600;
    double memoryBudgetMb = 1024;  // the Gaussians' training memory, as livgm train's
    unsigned threads = 2;
    uint64_t seed = 1;
};

// Why a rig cannot be mapped live (no camera, no extrinsic, lens distortion); empty when it can.
std::string liveMapUnusable(const core::RigDescription& rig);

class LiveMap {
  public:
    // The rig must pass liveMapUnusable. `lio` must outlive this.
    LiveMap(core::Bus& bus, const core::RigDescription& rig, const LiveLio& lio, LiveMapOptions options);
    ~LiveMap();
    // After the bus is closed and the LIO has finished: the last frames and points join (not
    // trained any more), then SESSION/map gets gaussians.ply, checkpoint.bin, renders/ and
    // train_stats.json.
    core::Status finish(const std::string& sessionDir);

  private:
    void run();
    // Decodes the camera frames waiting in the queue; false once it is closed and empty.
    bool takeFrames(std::chrono::milliseconds wait);
    // Poses the waiting frames the LIO has passed and adds the points it kept since.
    void grow(const LiveLio::Progress& progress, core::WorkerPool& pool);
    double dataSeconds() const;  // the camera's stamps since the first frame
    bool withinBudget() const;
    void trainABit(core::WorkerPool& pool);

    const core::CameraDescription camera_;
    const Eigen::Isometry3d bodyFromCamera_;
    const LiveLio& lio_;
    const LiveMapOptions options_;
    std::shared_ptr<core::MessageQueue> queue_;
    std::thread thread_;

    std::deque<mapping::gaussians::Keyframe> waiting_;  // decoded, not posed yet
    std::vector<mapping::gaussians::Keyframe> training_, heldOut_;
    mapping::gaussians::GaussianCloud cloud_;
    mapping::gaussians::TrainerState state_;
    std::vector<mapping::gaussians::IterationStats> history_;
    size_t pointsTaken_ = 0;  // of the LIO's kept points, those already in the map
    uint64_t abandonedStarts_ = 0;  // the LIO's, when the map began
    int64_t firstStampNs_ = -1, lastStampNs_ = -1;
    double trainingSeconds_ = 0, growSeconds_ = 0;  // what the budget counts
    double lastIterationSeconds_ = 0.05;
    size_t framesPosed_ = 0, framesUnposed_ = 0, framesLetGo_ = 0, undecodable_ = 0;
    size_t gaussiansFromLidar_ = 0, heldBackByBudget_ = 0;
    std::string firstError_;  // the first frame that could not be decoded, or a stop of training
    std::string stopped_;
};

}  // namespace livgm::apps
