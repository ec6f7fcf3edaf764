// SPDX-License-Identifier: MIT
#include "live_map.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>

#include "livgm/core/json_writer.hpp"
#include "livgm/mapping/gaussians/colour_init.hpp"
#include "livgm/mapping/gaussians/initialisation.hpp"
#include "livgm/sim/world.hpp"
#include "train_outputs.hpp"

namespace livgm::apps {

namespace g = mapping::gaussians;
using Clock = std::chrono::steady_clock;

namespace {

// How often the map looks at the LIO's progress: new points come with every scan, and a
// look costs a plane lookup of every kept point under the LIO's lock and a render of the whole
// map for each frame that colours the new Gaussians (in the 14 s test, a third of the budget
// when it was every second from ten frames).
constexpr auto kGrowEvery = std::chrono::seconds(2);
// A run of iterations lasts about this long, so the queue is emptied at least this often.
constexpr double kRunSeconds = 0.2;
// New Gaussians take their colour from the latest frames: those that saw them.
constexpr size_t kColourFrames = 5;
// Frames the LIO has not reached yet, at most (a LIO that never starts must not hoard them).
constexpr size_t kMaxWaitingFrames = 100;

// Every other one, from the first.
void thinByHalf(std::vector<g::Keyframe>& frames) {
    size_t kept = 0;
    for (size_t i = 0; i < frames.size(); i += 2, ++kept)
        if (kept != i) frames[kept] = std::move(frames[i]);  // a self-move would empty it
    frames.resize(kept);
}

}  // namespace

std::string liveMapUnusable(const core::RigDescription& rig) {
    if (rig.cameras.empty()) return "the rig has no camera to train the map on";
    const auto& camera = rig.cameras.front();
    if (!camera.extrinsic.given)
        return "camera '" + camera.name +
               "' has no extrinsic: its frames cannot be posed without where it sits on the rig (add "
               "extrinsic: {translation: [x, y, z], rotation_rpy_deg: [r, p, y]})";
    if (auto s = g::trainableCamera(camera); !s.isOk()) return s.message();
    return "";
}

LiveMap::LiveMap(core::Bus& bus, const core::RigDescription& rig, const LiveLio& lio, LiveMapOptions options)
    : camera_(rig.cameras.front()),
      bodyFromCamera_(sim::toIsometry(camera_.extrinsic)),
      lio_(lio),
      options_(options),
      queue_(bus.subscribe("map", 256, 256'000'000, {camera_.topicPrefix + "/image_raw"})) {
    thread_ = std::thread([this] { run(); });
}

LiveMap::~LiveMap() {
    queue_->close();
    if (thread_.joinable()) thread_.join();
}

void LiveMap::run() {
    pthread_setname_np(pthread_self(), "map");
    // The lowest priority, before the pool's threads start (they inherit it): the recorder,
    // the drivers and the LIO always come first.
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
    core::WorkerPool pool(options_.threads);
    auto nextGrow = Clock::now() + kGrowEvery;
    while (true) {
        const bool trainable = withinBudget();
        if (!takeFrames(trainable ? std::chrono::milliseconds(0) : std::chrono::milliseconds(50))) break;
        if (Clock::now() >= nextGrow) {
            // Growing the map (shaping and colouring the new Gaussians) is the map's work too,
            // and counts against the budget with the training.
            const auto started = Clock::now();
            grow(lio_.progress(), pool);
            growSeconds_ += std::chrono::duration<double>(Clock::now() - started).count();
            nextGrow = Clock::now() + kGrowEvery;
        }
        if (trainable) trainABit(pool);
    }
}

bool LiveMap::takeFrames(std::chrono::milliseconds wait) {
    while (auto message = queue_->pop(wait)) {
        wait = std::chrono::milliseconds(0);
        const auto* image = std::get_if<std::shared_ptr<const core::Image>>(&message->payload);
        if (!image) continue;
        auto frame = g::unposedKeyframe(**image, camera_, options_.downscale);
        if (!frame.isOk()) {
            if (undecodable_++ == 0) {
                firstError_ = frame.status().message();
                spdlog::error("map: {} (the map trains on no such frame)", firstError_);
            }
            continue;
        }
        if (firstStampNs_ < 0) firstStampNs_ = frame->stampNs;
        lastStampNs_ = std::max(lastStampNs_, frame->stampNs);
        waiting_.push_back(std::move(frame).value());
        if (waiting_.size() > kMaxWaitingFrames) waiting_.pop_front(), ++framesUnposed_;
    }
    return !queue_->closedAndEmpty();
}

void LiveMap::grow(const LiveLio::Progress& progress, core::WorkerPool& pool) {
    if (progress.abandonedStarts != abandonedStarts_) {
        // The LIO started again in a new world: what was posed in the old one is let go.
        spdlog::info("map: the LIO made its start again; the map starts over");
        abandonedStarts_ = progress.abandonedStarts;
        framesLetGo_ += training_.size() + heldOut_.size();
        training_.clear(), heldOut_.clear(), history_.clear();
        cloud_ = {};
        state_ = {};
        pointsTaken_ = 0;
        trainingSeconds_ = growSeconds_ = 0;
        firstStampNs_ = waiting_.empty() ? -1 : waiting_.front().stampNs;
    }
    const auto& trajectory = progress.trajectory;
    if (trajectory.empty()) return;
    const int64_t reached = trajectory.back().stampNs;
    while (!waiting_.empty() && waiting_.front().stampNs <= reached) {
        g::Keyframe frame = std::move(waiting_.front());
        waiting_.pop_front();
        if (!g::poseKeyframe(frame, trajectory, bodyFromCamera_)) {
            ++framesUnposed_;  // before the LIO started, or in a gap of it
            continue;
        }
        const bool heldOut = options_.holdOutEvery > 0 && framesPosed_ % size_t(options_.holdOutEvery) == 0;
        ++framesPosed_;
        if (heldOut) {
            heldOut_.push_back(std::move(frame));
            continue;
        }
        // Next in the trainer's epoch: each frame is trained on while its part of the map is
        // new, so every part gets its share however late it joined (the rest of the epoch,
        // in its shuffled order, waits behind).
        if (state_.iteration > 0) state_.order.push_back(training_.size());
        training_.push_back(std::move(frame));
    }
    const size_t heldOutCap = options_.holdOutEvery > 0 ? std::max<size_t>(options_.maxFrames / options_.holdOutEvery, 1) : 1;
    while (training_.size() > options_.maxFrames) {
        framesLetGo_ += training_.size() / 2, thinByHalf(training_);
        state_.order.clear();  // its indices named the frames before; a new epoch begins
    }
    while (heldOut_.size() > heldOutCap) framesLetGo_ += heldOut_.size() / 2, thinByHalf(heldOut_);

    // The LIO's new points, shaped with all the points of their planes.
    const auto& points = progress.points;
    if (points.points.size() <= pointsTaken_ || training_.empty()) return;
    const g::GaussianCloud shaped = g::gaussiansFromPlanePoints(points);
    size_t room = points.points.size() - pointsTaken_;
    if (options_.memoryBudgetMb > 0) {
        const size_t cap = g::gaussiansWithinBudget(size_t(options_.memoryBudgetMb * 1024 * 1024), shaped.shDegree);
        const size_t left = cap > cloud_.size() ? cap - cloud_.size() : 0;
        if (left < room) heldBackByBudget_ += room - left, room = left;
    }
    if (room > 0) {
        // Coloured in a copy of the whole map, so that the map's own surfaces hide what is
        // behind them; the trained Gaussians keep their colours.
        g::GaussianCloud scratch = cloud_;
        if (scratch.size() == 0) scratch.shDegree = shaped.shDegree;
        const size_t first = scratch.size();
        g::GaussianCloud added;
        added.shDegree = shaped.shDegree;
        added.append(shaped, pointsTaken_);
        added.resize(room);
        scratch.append(added, 0);
        const size_t from = training_.size() > kColourFrames ? training_.size() - kColourFrames : 0;
        const std::vector<g::Keyframe> latest(training_.begin() + std::ptrdiff_t(from), training_.end());
        g::colourFromKeyframes(scratch, latest, pool);
        if (cloud_.size() == 0) cloud_.shDegree = shaped.shDegree;
        cloud_.append(scratch, first);
        g::growTrainerState(state_, room, cloud_.shDegree);
        gaussiansFromLidar_ += room;
    }
    pointsTaken_ = points.points.size();
}

double LiveMap::dataSeconds() const {
    return firstStampNs_ < 0 ? 0 : double(lastStampNs_ - firstStampNs_) * 1e-9;
}

bool LiveMap::withinBudget() const {
    if (firstStampNs_ < 0 || !stopped_.empty() || state_.iteration >= options_.iterations) return false;
    return trainingSeconds_ + growSeconds_ < options_.budget * dataSeconds() && !training_.empty() &&
           cloud_.size() > 0;
}

void LiveMap::trainABit(core::WorkerPool& pool) {
    g::TrainOptions to;
    to.iterations = options_.iterations;
    to.seed = options_.seed;
    to.memoryBudgetBytes = size_t(options_.memoryBudgetMb * 1024 * 1024);
    const int run = std::clamp(int(kRunSeconds / std::max(lastIterationSeconds_, 1e-3)), 1, 50);
    to.stopAfter = state_.iteration + run;
    const auto started = Clock::now();
    const auto result = g::trainGaussians(cloud_, training_, pool, to, {}, &state_);
    const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    trainingSeconds_ += seconds;
    if (!result.history.empty()) lastIterationSeconds_ = seconds / double(result.history.size());
    history_.insert(history_.end(), result.history.begin(), result.history.end());
    if (!result.stopped.empty()) {
        stopped_ = result.stopped;
        spdlog::error("map: {}", stopped_);
    }
}

core::Status LiveMap::finish(const std::string& sessionDir) {
    queue_->close();
    if (thread_.joinable()) thread_.join();
    core::WorkerPool pool(options_.threads);
    const auto progress = lio_.progress();  // the LIO has finished: its last poses and points
    grow(progress, pool);
    const std::string dir = sessionDir + "/map";
    if (training_.empty())
        return {core::StatusCode::Unavailable,
                framesPosed_ + framesUnposed_ == 0
                    ? "no camera frame reached the map (" + camera_.topicPrefix + "/image_raw)" +
                          (firstError_.empty() ? std::string() : ": " + firstError_)
                    : "none of the camera's frames fell inside the LIO's trajectory"};
    if (cloud_.size() == 0) return {core::StatusCode::Unavailable, "the LIO kept no point to start the map from"};
    if (state_.iteration == 0)
        spdlog::warn("map: no time to train ({} s of data went by at {:.2f} s of training per s; a replay at "
                     "--rate 0 leaves none): the map is the LiDAR start, coloured; livgm train trains it",
                     dataSeconds(), options_.budget);
    // What the LiDAR start alone gives (as livgm train's "before"): every point, coloured from
    // every frame, untrained, on the background a fresh map of these frames starts from.
    g::GaussianCloud untrained = g::gaussiansFromPlanePoints(progress.points);
    g::colourFromKeyframes(untrained, training_, pool);
    g::setStartingBackground(untrained, training_, {});
    const double before = meanOf(g::framePsnr(untrained, heldOut_, pool));
    const auto after = g::framePsnr(cloud_, heldOut_, pool);
    size_t cloned = 0, split = 0, pruned = 0, heldBack = heldBackByBudget_;
    for (const auto& s : history_) cloned += s.cloned, split += s.split, pruned += s.pruned, heldBack += s.heldBack;
    const auto runFields = [&](core::JsonWriter& j) {
        j.field("case", std::string())
            .field("live", true)
            .field("init", "lidar")
            .field("optimise_positions", true)
            .field("optimise_shape", true)
            .field("refine_poses", false)
            .field("gaussians_from_lidar", uint64_t{gaussiansFromLidar_})
            .field("gaussians", uint64_t{cloud_.size()})
            .field("densify", true)
            .field("cloned", uint64_t{cloned})
            .field("split", uint64_t{split})
            .field("pruned", uint64_t{pruned})
            .field("held_back_by_budget", uint64_t{heldBack})
            .field("memory_budget_mb", options_.memoryBudgetMb)
            .field("training_frames", uint64_t{training_.size()})
            .field("held_out_frames", uint64_t{heldOut_.size()})
            .field("frames_posed", uint64_t{framesPosed_})
            .field("frames_outside_trajectory", uint64_t{framesUnposed_})
            .field("frames_let_go", uint64_t{framesLetGo_})
            .field("frames_undecodable", uint64_t{undecodable_})
            .field("downscale", options_.downscale)
            .field("budget_s_per_s", options_.budget)
            .field("data_seconds", dataSeconds())
            .field("training_seconds", trainingSeconds_)
            .field("growing_seconds", growSeconds_)
            .field("iterations_done", int64_t{state_.iteration})
            .field("iterations_planned", options_.iterations)
            .field("held_out_psnr_before_db", before)
            .field("held_out_psnr_db", meanOf(after))
            .field("stopped", stopped_);
    };
    if (auto s = writeTrainedMap(dir, {cloud_, state_, heldOut_, after, history_}, runFields, pool); !s.isOk())
        return s;
    spdlog::info("map: {} iterations in {:.0f} s (and {:.0f} s growing the map) over {:.0f} s of data ({:.2f} s/s); "
                 "{} Gaussians ({} from the LiDAR); held-out PSNR {:.2f} dB ({:.2f} untrained); {}/gaussians.ply",
                 state_.iteration, trainingSeconds_, growSeconds_, dataSeconds(),
                 dataSeconds() > 0 ? (trainingSeconds_ + growSeconds_) / dataSeconds() : 0.0,
                 cloud_.size(), gaussiansFromLidar_, meanOf(after), before, dir);
    if (!stopped_.empty()) return {core::StatusCode::Internal, stopped_ + " (" + dir + " holds that map)"};
    return core::Status::ok();
}

}  // namespace livgm::apps
