// SPDX-License-Identifier: MIT
// livgm train SESSION: a Gaussian map from a mapped session (after livgm lio): initialised from
// the LIO's registered points (or a baseline), coloured from the camera frames, refined
// photometrically on them, evaluated on every 8th frame held out. Writes map/gaussians.ply
// (the standard 3DGS PLY) and map/train_stats.json; --case all trains the paper's four Table II
// cases into map/case_<name>/ and writes the comparison to map/cases.md and map/cases.json.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/mapping/gaussians/colour_init.hpp"
#include "livgm/mapping/gaussians/gaussian_ply.hpp"
#include "livgm/mapping/gaussians/initialisation.hpp"
#include "livgm/mapping/gaussians/lidar_depth.hpp"
#include "livgm/mapping/gaussians/train_checkpoint.hpp"
#include "livgm/mapping/gaussians/trainer.hpp"
#include "livgm/mapping/gaussians/vision_points.hpp"
#include "livgm/sim/world.hpp"
#include "text_output.hpp"
#include "train_cases.hpp"
#include "train_outputs.hpp"

namespace livgm::apps {
namespace {

namespace g = mapping::gaussians;

struct TrainCommandOptions {
    std::string session;
    std::string out;  // default SESSION/map
    std::string init = "lidar";
    std::string caseName;  // I, II, III, IV or all; empty: the flags decide
    int iterations = 3000;
    int downscale = 2;
    int holdOutEvery = 8;
    unsigned threads = 2;
    uint64_t seed = 1;
    bool densify = true;
    bool refinePoses = false;
    bool resume = false;
    double memoryBudgetMb = 1024;
    std::string background = "learn";
    double depthWeight = 0;
};

// --background: learn (from the frames' mean colour), mean (fixed there) or R,G,B (fixed).
struct BackgroundChoice {
    bool learn = true;
    std::optional<std::array<double, 3>> colour;
};

core::Result<BackgroundChoice> parseBackground(const std::string& text) {
    if (text == "learn") return BackgroundChoice{true, std::nullopt};
    if (text == "mean") return BackgroundChoice{false, std::nullopt};
    std::array<double, 3> colour{};
    char end = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &colour[0], &colour[1], &colour[2], &end) == 3 &&
        std::all_of(colour.begin(), colour.end(), [](double c) { return c >= 0 && c <= 1; }))
        return BackgroundChoice{false, colour};
    return core::Status(core::StatusCode::InvalidInput,
                        "--background: '" + text + "' is not learn, mean or R,G,B with each in [0, 1] (e.g. 0,0,0)");
}

core::Status invalid(std::string why) { return {core::StatusCode::InvalidInput, std::move(why)}; }

bool knownInit(const std::string& init) {
    return init == "lidar" || init == "vision" || init == "random" || init == "sparse";
}
constexpr const char* kInits = "lidar, vision, random, sparse";

constexpr float kOutsideMapMarginM = 5;

struct TrainInputs {
    g::PlanePoints points;
    std::vector<g::Keyframe> training, heldOut;
    g::VisionPoints visionPoints;  // when a run starts from them
};

// Structure from motion's frames: at most half the full size (pixel matching fixes depth, so
// finer than training), and about 300 of them over the session, as SfM users thin a video.
constexpr int kVisionDownscale = 2;
constexpr double kVisionFrames = 300;

core::Result<g::VisionPoints> visionStart(const TrainCommandOptions& o, const core::CameraDescription& camera,
                                          const mapping::Trajectory& trajectory, core::WorkerPool& pool) {
    const double seconds = double(trajectory.back().stampNs - trajectory.front().stampNs) * 1e-9;
    g::KeyframeOptions ko;
    ko.downscale = std::min(o.downscale, kVisionDownscale);
    ko.every = std::max(1, int(std::ceil(seconds * camera.rateHz / kVisionFrames)));
    auto load = g::loadKeyframes(o.session, camera, sim::toIsometry(camera.extrinsic), trajectory, ko);
    if (!load.isOk()) return load.status();
    g::VisionPointsOptions vo;
    vo.seed = o.seed;
    g::VisionPointsStats stats;
    auto points = g::visionPoints(load->frames, vo, pool, &stats);
    spdlog::info("train: vision-only start from {} frames at 1/{}: {} corners, {} matched in two more frames, "
                 "{} triangulated; {} kept",
                 stats.referenceFrames, ko.downscale, stats.corners, stats.matched, stats.triangulated,
                 points.positions.size());
    if (points.positions.empty())
        return invalid("the camera frames gave no point for a vision-only start (too little texture or "
                       "parallax: the rig stood still or looked at blank walls); start from the LiDAR's points instead "
                       "(--init lidar, or cases II to IV)");
    return points;
}

// Everything a run reads from the session; each failure says what to run or pass instead.
core::Result<TrainInputs> loadInputs(const TrainCommandOptions& o, const std::string& map, bool needVision,
                                     core::WorkerPool& pool) {
    auto rig = core::loadRigDescription(o.session + "/rig.yaml");
    if (!rig.isOk()) return invalid(rig.status().message() + " (pass a session folder)");
    if (rig->cameras.empty()) return invalid(o.session + "/rig.yaml has no camera to train on");
    const auto& camera = rig->cameras.front();
    if (!camera.extrinsic.given)
        return invalid("camera '" + camera.name + "' in " + o.session +
                       "/rig.yaml has no extrinsic: the frames cannot be posed without where the camera "
                       "sits on the rig (add extrinsic: {translation: [x, y, z], rotation_rpy_deg: [r, p, y]})");
    auto trajectory = mapping::readTumTrajectory(map + "/trajectory.tum");
    if (!trajectory.isOk())
        return invalid(trajectory.status().message() + " (run livgm lio " + o.session + " first)");
    auto points = mapping::readPlanePointsPly(map + "/points.ply");
    if (!points.isOk())
        return invalid(points.status().message() + " (run livgm lio " + o.session + " first)");
    g::KeyframeOptions ko;
    ko.downscale = o.downscale;
    auto load = g::loadKeyframes(o.session, camera, sim::toIsometry(camera.extrinsic), trajectory.value(), ko);
    if (!load.isOk()) return load.status();
    TrainInputs in;
    in.points = std::move(points.value());
    if (needVision) {
        auto vision = visionStart(o, camera, trajectory.value(), pool);
        if (!vision.isOk()) return vision.status();
        in.visionPoints = std::move(vision).value();
    }
    // A handheld rig is always inside what its LiDAR saw: a frame posed well outside the
    // points' bounds has a pose that does not belong to this map.
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
    for (const auto& p : in.points.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Eigen::Vector3f margin = Eigen::Vector3f::Constant(kOutsideMapMarginM);
    std::vector<g::Keyframe> inside;
    for (auto& f : load->frames) {
        const Eigen::Vector3f c = f.pose.centreInWorld();
        if ((c.array() >= (lo - margin).array()).all() && (c.array() <= (hi + margin).array()).all())
            inside.push_back(std::move(f));
    }
    const size_t outside = load->frames.size() - inside.size();
    if (inside.empty())
        return invalid(fmt::format(
            "every camera frame is posed more than {} m outside the map's points ([{:.1f} {:.1f} {:.1f}] to "
            "[{:.1f} {:.1f} {:.1f}] m): the trajectory and points.ply do not belong together (make both "
            "with one livgm lio run)",
            kOutsideMapMarginM, lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()));
    if (outside > 0)
        spdlog::warn("train: {} of {} camera frames are posed more than {} m outside the map's points; left out",
                     outside, load->frames.size(), kOutsideMapMarginM);
    for (size_t i = 0; i < inside.size(); ++i)
        (o.holdOutEvery > 0 && i % size_t(o.holdOutEvery) == 0 ? in.heldOut : in.training)
            .push_back(std::move(inside[i]));
    if (in.training.empty()) return invalid("no camera frame is left to train on");
    return in;
}

core::Result<g::GaussianCloud> initialCloud(const TrainInputs& in, const std::string& init, uint64_t seed) {
    const auto& points = in.points;
    if (init == "lidar") return g::gaussiansFromPlanePoints(points);
    if (init == "vision") return g::gaussiansAtPoints(in.visionPoints.positions, in.visionPoints.colours);
    if (!knownInit(init)) return invalid("--init: '" + init + "' is not one of " + kInits);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& p : points.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return init == "random" ? g::randomGaussians(lo, hi, points.points.size(), seed)
                            : g::sparseGaussians(points, 0.1, 3000, 0.02, seed);
}

struct CaseOutcome {
    TrainCase setup;
    size_t initial = 0, final = 0, cloned = 0, split = 0, pruned = 0, heldBack = 0;
    double before = 0, after = 0, seconds = 0;
    double poseShiftM = 0, poseShiftDeg = 0;  // mean change of the training frames' poses
    std::string stopped;                     // why training stopped early, if it did
};

// One training run into `dir`: gaussians.ply, three held-out renders beside their frames, and
// train_stats.json.
core::Result<CaseOutcome> trainInto(const TrainInputs& in, const TrainCommandOptions& o, const TrainCase& setup,
                                    const BackgroundChoice& background, const std::string& dir,
                                    core::WorkerPool& pool) {
    CaseOutcome out;
    out.setup = setup;
    g::GaussianCloud cloud;
    g::TrainerState state;
    g::ColourInitStats colours;
    if (o.resume) {
        // Where the last run stopped: its map and its checkpoint, written together.
        auto saved = g::readGaussianPly(dir + "/gaussians.ply");
        if (!saved.isOk()) return invalid(saved.status().message() + " (nothing to resume: train without --resume)");
        cloud = std::move(saved.value());
        auto checkpoint = g::readCheckpoint(dir + "/checkpoint.bin", cloud.size());
        if (!checkpoint.isOk()) return invalid(checkpoint.status().message());
        state = std::move(checkpoint.value());
        if (state.poses.size() != in.training.size())
            return invalid(dir + "/checkpoint.bin was trained on " + std::to_string(state.poses.size()) +
                           " frames, this session gives " + std::to_string(in.training.size()) +
                           " (resume with the --hold-out-every of that run)");
        if (state.iteration >= o.iterations)
            return invalid("the checkpoint is at iteration " + std::to_string(state.iteration) +
                           " already: pass a larger --iterations to train on");
        spdlog::info("train: resuming {} Gaussians at iteration {} of {}", cloud.size(), state.iteration, o.iterations);
    } else {
        auto start = initialCloud(in, setup.init, o.seed);
        if (!start.isOk()) return start.status();
        cloud = std::move(start.value());
        // Structure from motion's points come with the colours the frames saw at them; the
        // others are coloured from the frames where the map's own depth shows them.
        if (setup.init == "vision")
            colours.coloured = cloud.size();
        else
            colours = g::colourFromKeyframes(cloud, in.training, pool);
        if (colours.coloured == 0)
            return invalid("no Gaussian of the map is in view of any training frame: the trajectory and "
                           "points.ply do not belong together (make both with one livgm lio run)");
    }
    g::TrainOptions to;
    to.iterations = o.iterations;
    to.seed = o.seed;
    to.optimisePositions = setup.positions;
    to.optimiseShape = setup.shape;
    to.refinePoses = setup.refinePoses;
    to.densify.enabled = o.densify;
    to.memoryBudgetBytes = size_t(o.memoryBudgetMb * 1024 * 1024);
    to.learnBackground = background.learn;
    to.background = background.colour;
    // The LiDAR's depth holds a map that starts from the LiDAR; a vision-only start has none.
    if (setup.init == "lidar") to.depthWeight = o.depthWeight;
    // The start as training sees it: on the background it starts from (a resumed map has its own).
    if (!o.resume) g::setStartingBackground(cloud, in.training, to);
    out.before = meanOf(g::framePsnr(cloud, in.heldOut, pool));
    out.initial = cloud.size();
    if (!o.resume)
        spdlog::info("train{}: {} Gaussians ({} init, {} coloured from {} frames, {} from their neighbours, {} "
                     "unseen); {} frames held out: {:.2f} dB before training",
                     setup.name.empty() ? "" : " case " + setup.name, cloud.size(), setup.init, colours.coloured,
                     in.training.size(), colours.fromNeighbours, colours.unseen, in.heldOut.size(), out.before);
    const bool tty = isatty(STDERR_FILENO) == 1;
    const auto run = g::trainGaussians(
        cloud, in.training, pool, to,
        [&](const g::IterationStats& s) {
            if (tty && (s.iteration % 20 == 0 || s.iteration == o.iterations))
                std::fprintf(stderr, "\r\033[Ktrain: %d / %d, loss %.4f, %zu Gaussians, %.0f ms", s.iteration,
                             o.iterations, s.loss, s.gaussians, s.seconds * 1e3);
        },
        &state);
    if (tty) std::fprintf(stderr, "\n");
    const auto& history = run.history;
    const auto& refined = run.poses;
    out.stopped = run.stopped;
    const auto after = g::framePsnr(cloud, in.heldOut, pool);
    out.after = meanOf(after);
    out.final = cloud.size();
    for (const auto& s : history) {
        out.cloned += s.cloned, out.split += s.split, out.pruned += s.pruned, out.heldBack += s.heldBack;
        out.seconds += s.seconds;
    }
    if (setup.refinePoses && !refined.empty()) {
        for (size_t i = 0; i < refined.size(); ++i) {
            const Eigen::Matrix3f r = refined[i].rotation * in.training[i].pose.rotation.transpose();
            out.poseShiftM += (refined[i].centreInWorld() - in.training[i].pose.centreInWorld()).norm();
            out.poseShiftDeg += Eigen::AngleAxisf(r).angle() * 180 / M_PI;
        }
        out.poseShiftM /= double(refined.size()), out.poseShiftDeg /= double(refined.size());
    }

    const auto runFields = [&](core::JsonWriter& j) {
        j.field("case", setup.name)
            .field("resumed_at_iteration", o.resume ? int64_t(history.empty() ? 0 : history.front().iteration - 1) : int64_t(0))
            .field("init", setup.init)
            .field("optimise_positions", setup.positions)
            .field("optimise_shape", setup.shape)
            .field("refine_poses", setup.refinePoses)
            .field("depth_weight", to.depthWeight)
            .field("gaussians_initial", uint64_t{out.initial})
            .field("gaussians", uint64_t{out.final})
            .field("densify", o.densify && setup.positions)
            .field("cloned", uint64_t{out.cloned})
            .field("split", uint64_t{out.split})
            .field("pruned", uint64_t{out.pruned})
            .field("held_back_by_budget", uint64_t{out.heldBack})
            .field("memory_budget_mb", o.memoryBudgetMb)
            .field("coloured", uint64_t{colours.coloured})
            .field("coloured_from_neighbours", uint64_t{colours.fromNeighbours})
            .field("training_frames", uint64_t{in.training.size()})
            .field("held_out_frames", uint64_t{in.heldOut.size()})
            .field("downscale", o.downscale)
            .field("training_seconds", out.seconds)
            .field("mean_pose_change_m", out.poseShiftM)
            .field("mean_pose_change_deg", out.poseShiftDeg)
            .field("held_out_psnr_before_db", out.before)
            .field("held_out_psnr_db", out.after)
            .field("stopped", out.stopped);
    };
    if (auto s = writeTrainedMap(dir, {cloud, state, in.heldOut, after, history}, runFields, pool); !s.isOk())
        return s;
    spdlog::info("train{}: {} iterations in {:.0f} s; {} -> {} Gaussians ({} cloned, {} split, {} pruned{}); "
                 "held-out PSNR {:.2f} dB (was {:.2f}); {}/gaussians.ply",
                 setup.name.empty() ? "" : " case " + setup.name, history.size(), out.seconds, out.initial,
                 out.final, out.cloned, out.split, out.pruned,
                 out.heldBack > 0 ? fmt::format(", {} held back by the memory budget", out.heldBack) : std::string(),
                 out.after, out.before, dir);
    return out;
}

// The Table II comparison, as the paper lays it out, for a person and for a script.
core::Status writeCaseTable(const std::string& map, const std::vector<CaseOutcome>& cases, int iterations) {
    std::string md = "| case | setup | start | Gaussians | held-out PSNR before | after " + std::to_string(iterations) +
                     " iterations | training time |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    core::JsonWriter j;
    j.beginObject().field("iterations", iterations).key("cases").beginArray();
    for (const auto& c : cases) {
        md += fmt::format("| {} | {} | {} | {} → {} | {:.2f} dB | {:.2f} dB | {:.0f} s |\n", c.setup.name,
                          c.setup.description, c.setup.init, c.initial, c.final, c.before, c.after, c.seconds);
        j.beginObject()
            .field("case", c.setup.name)
            .field("init", c.setup.init)
            .field("gaussians_initial", uint64_t{c.initial})
            .field("gaussians", uint64_t{c.final})
            .field("held_out_psnr_before_db", c.before)
            .field("held_out_psnr_db", c.after)
            .field("training_seconds", c.seconds)
            .field("stats", "case_" + c.setup.name + "/train_stats.json")
            .endObject();
    }
    j.endArray().endObject();
    if (auto s = writeTextAtomically(map + "/cases.md", md); !s.isOk()) return s;
    return writeTextAtomically(map + "/cases.json", j.str());
}

int train(const TrainCommandOptions& o, bool initGiven) {
    const auto fail = [](int code, const std::string& why) {
        std::cerr << "livgm train: " << why << "\n";
        return code;
    };
    const std::string map = o.out.empty() ? o.session + "/map" : o.out;
    std::vector<TrainCase> runs;
    if (o.caseName.empty()) {
        runs.push_back({"", o.init, true, true, o.refinePoses, "as the flags say"});
    } else if (initGiven) {
        return fail(2, "--case chooses the start itself; leave out --init");
    } else if (o.caseName == "all") {
        runs = paperCases();
    } else if (auto c = trainCaseNamed(o.caseName)) {
        runs.push_back(*c);
    } else {
        return fail(2, "--case: '" + o.caseName + "' is not one of I, II, III, IV, all");
    }
    const auto background = parseBackground(o.background);
    if (!background.isOk()) return fail(2, background.status().message());
    if (o.caseName.empty() && !knownInit(o.init))
        return fail(2, "--init: '" + o.init + "' is not one of " + kInits);
    const bool needVision =
        !o.resume && std::any_of(runs.begin(), runs.end(), [](const TrainCase& c) { return c.init == "vision"; });
    const bool lidarDepth = o.depthWeight > 0 && std::any_of(runs.begin(), runs.end(), [](const TrainCase& c) {
        return c.init == "lidar";
    });
    if (o.depthWeight > 0 && !lidarDepth)
        return fail(2, "--depth-weight holds a map that starts from the LiDAR's points to the LiDAR's depth; this run "
                       "starts from " + runs.front().init + " points (leave --depth-weight out, or train a LiDAR start: "
                       "--init lidar, or cases II to IV)");
    core::WorkerPool pool(o.threads);
    auto inputs = loadInputs(o, map, needVision, pool);
    if (!inputs.isOk()) return fail(2, inputs.status().message());
    if (lidarDepth) {
        const double share =
            g::attachLidarDepth(inputs->training, g::gaussiansFromPlanePoints(inputs->points), pool);
        spdlog::info("train: the LiDAR's depth covers {:.0f} % of the training frames' pixels (weight {}, for "
                     "the LiDAR starts only)",
                     100 * share, o.depthWeight);
    }
    std::vector<CaseOutcome> outcomes;
    for (const auto& run : runs) {
        const std::string dir = o.caseName == "all" ? map + "/case_" + run.name : map;
        auto outcome = trainInto(inputs.value(), o, run, background.value(), dir, pool);
        if (!outcome.isOk())
            return fail(outcome.status().code() == core::StatusCode::InvalidInput ? 2 : 1, outcome.status().message());
        // The map of the last good iteration is written; the run still fails, and says why.
        if (!outcome->stopped.empty()) return fail(1, outcome->stopped + " (" + dir + " holds that map)");
        outcomes.push_back(outcome.value());
        std::cout << dir << "/gaussians.ply\n";
    }
    if (o.caseName == "all") {
        if (auto s = writeCaseTable(map, outcomes, o.iterations); !s.isOk()) return fail(1, s.message());
        std::cout << map << "/cases.md\n";
    }
    return 0;
}

}  // namespace

Command addTrainCommand(CLI::App& app) {
    auto o = std::make_shared<TrainCommandOptions>();
    app.add_option("session", o->session, "A session folder mapped by livgm lio")->required();
    app.add_option("--out", o->out, "Map folder (default SESSION/map): reads trajectory.tum and points.ply there");
    auto* init = app.add_option("--init", o->init,
                                "Start: lidar (the LIO's points), vision (points triangulated from the camera frames, as "
                                "structure from motion gives), random, or sparse (3000 of the LiDAR's points, noisy)")
                     ->capture_default_str();
    app.add_option("--case", o->caseName,
                   "The paper's Table II setups: I (vision-only start, all optimised), II (LiDAR start, "
                   "colour and opacity only), III (+ positions), IV (+ rotations, scales and frame "
                   "poses), or all (the four, into MAP/case_*, with MAP/cases.md and cases.json)");
    app.add_option("--iterations", o->iterations)->check(CLI::Range(0, 1000000))->capture_default_str();
    app.add_option("--downscale", o->downscale, "Train on frames this many times smaller")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    app.add_option("--hold-out-every", o->holdOutEvery, "Every n-th frame is held out for evaluation (0: none)")
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    app.add_option("--threads", o->threads)->check(CLI::Range(1u, 256u))->capture_default_str();
    app.add_option("--seed", o->seed)->capture_default_str();
    app.add_flag("--densify,!--no-densify", o->densify,
                 "Clone, split and prune Gaussians during the first half of the run (3DGS's schedule)")
        ->capture_default_str();
    app.add_flag("--refine-poses", o->refinePoses, "Refine the training frames' poses too (what case IV does)");
    app.add_flag("--resume", o->resume,
                 "Go on from MAP/gaussians.ply and MAP/checkpoint.bin (written by every run) up to --iterations");
    app.add_option("--memory-budget-mb", o->memoryBudgetMb,
                   "Training memory the map may grow to (parameters, gradients, Adam moments); "
                   "densification stops there")
        ->check(CLI::Range(1.0, 1e6))
        ->capture_default_str();
    app.add_option("--background", o->background,
                   "The colour where no Gaussian is (the sky, what no frame saw): learn (from the frames' "
                   "mean colour), mean (fixed there) or R,G,B in [0, 1] (fixed; 3DGS renders on 0,0,0). "
                   "The map keeps it")
        ->capture_default_str();
    app.add_option("--depth-weight", o->depthWeight,
                   "Weight of a depth term that holds a LiDAR start to the depth of the LIO's surfaces "
                   "(relative L1 on the rendered depth; 0: colour alone, as the paper)")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str();
    app.footer(
        "The trainer: Adam with the 3DGS learning rates and the loss 0.8 L1 + 0.2 D-SSIM on the "
        "camera frames posed by the LIO, with 3DGS's densification, pruning and opacity resets, "
        "optionally refining the frames' poses. Held-out frames keep the LIO's poses.");
    return [o, init] { return train(*o, init->count() > 0); };
}

}  // namespace livgm::apps
