// SPDX-License-Identifier: MIT
// livgm lio: the LiDAR-inertial odometry over a recorded (or synthetic) session. Writes the
// trajectory, the voxel map's planes and per-scan statistics into SESSION/map (or --out).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <numeric>

#include "commands.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"
#include "livgm/mapping/log/session_reader.hpp"
#include "livgm/mapping/voxelmap/plane_ply.hpp"
#include "livgm/sim/world.hpp"

namespace livgm::apps {
namespace {

struct LioOptions {
    std::string session;
    std::string out;
    std::string planarity = "eigenvalue";
    double planeThreshold = 0.0025;
    double etaThreshold = 0.1;
    double voxelSize = 0.5;
    double localMapRadius = 60;
    double downsample = 0.2;
    int maxPlanePoints = 50;
    int iterations = 5;
    double sigmaGate = 3;
};

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))];
}

core::Status writeStats(const std::string& path, const mapping::LidarInertialOdometry& lio) {
    const auto& stats = lio.scanStats();
    std::vector<double> ms;
    size_t degenerate = 0;
    for (const auto& s : stats) ms.push_back(s.seconds * 1e3), degenerate += s.degenerate;
    const auto& w = lio.warnings();
    core::JsonWriter j;
    j.beginObject();
    j.key("summary")
        .beginObject()
        .field("scans", uint64_t{stats.size()})
        .field("mean_ms", ms.empty() ? 0.0 : std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size())
        .field("p99_ms", percentile(ms, 0.99))
        .field("degenerate_scans", uint64_t{degenerate})
        .field("map_roots", uint64_t{lio.map().rootCount()})
        .endObject();
    j.key("warnings")
        .beginObject()
        .field("empty_scans", w.emptyScans)
        .field("nan_points", w.nanPoints)
        .field("imu_gaps", w.imuGaps)
        .field("imu_backwards", w.imuBackwards)
        .field("scan_backwards", w.scanBackwards)
        .field("scans_before_initialisation", w.scansWithoutImu)
        .field("unmatched_scans", w.unmatchedScans)
        .endObject();
    j.key("scans").beginArray();
    for (const auto& s : stats) {
        j.beginObject()
            .field("stamp_ns", s.stampNs)
            .field("ms", s.seconds * 1e3)
            .field("points_in", uint64_t{s.pointsIn})
            .field("points_used", uint64_t{s.pointsUsed})
            .field("iterations", s.iterations)
            .field("position_conditioning", s.positionConditioning)
            .field("degenerate", s.degenerate)
            .endObject();
    }
    j.endArray().endObject();
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) return core::Status(core::StatusCode::IoError, "cannot create " + path);
    std::fputs(j.str().c_str(), out);
    return std::fclose(out) == 0 ? core::Status::ok()
                                 : core::Status(core::StatusCode::IoError, "cannot write " + path);
}

int runLio(const LioOptions& options) {
    auto rig = core::loadRigDescription(options.session + "/rig.yaml");
    if (!rig.isOk()) {
        std::cerr << "livgm lio: " << rig.status().message()
                  << " (pass a session folder: it holds rig.yaml and log_NNN.mcap)\n";
        return 2;
    }
    if (rig->lidars.empty()) {
        std::cerr << "livgm lio: " << options.session << "/rig.yaml has no LiDAR\n";
        return 2;
    }
    const auto& lidar = rig->lidars.front();
    mapping::LioConfig config;
    config.lidarTopic = lidar.topicPrefix + "/lidar";
    config.imuTopic = lidar.topicPrefix + "/imu";
    // The built-in IMU sits with the LiDAR (the simulator puts it at the LiDAR's extrinsic).
    config.bodyFromImu = sim::toIsometry(lidar.extrinsic);
    config.rangeSigmaM = std::max(0.01, lidar.rangeNoiseM);
    config.map.voxelSize = options.voxelSize;
    config.map.localMapRadius = options.localMapRadius;
    config.map.maxPointsPerPlane = options.maxPlanePoints;
    config.downsampleM = options.downsample;
    config.maxIterations = options.iterations;
    config.map.sigmaGate = options.sigmaGate;
    config.map.planeThreshold = options.planeThreshold;
    config.map.etaThreshold = options.etaThreshold;
    if (options.planarity == "eta") {
        config.map.planarity = mapping::PlanarityTest::Eta;
    } else if (options.planarity != "eigenvalue") {
        std::cerr << "livgm lio: --planarity: '" << options.planarity
                  << "' is not one of eigenvalue, eta\n";
        return 2;
    }
    const std::string out = options.out.empty() ? options.session + "/map" : options.out;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) {
        std::cerr << "livgm lio: cannot create " << out << ": " << ec.message() << "\n";
        return 1;
    }

    mapping::LidarInertialOdometry lio(config);
    const bool tty = isatty(STDERR_FILENO) == 1;
    size_t shown = 0;
    auto read = mapping::readSession(options.session, {config.lidarTopic, config.imuTopic},
                                     [&](const core::Message& m) {
                                         lio.consume(m);
                                         if (tty && lio.scanStats().size() >= shown + 10) {
                                             shown = lio.scanStats().size();
                                             std::fprintf(stderr, "\r\033[Klio: %zu scans", shown);
                                         }
                                     });
    if (tty) std::fprintf(stderr, "\n");
    if (!read.isOk()) {
        std::cerr << "livgm lio: " << read.status().message() << "\n";
        return 2;
    }
    for (const auto& d : read->damage) spdlog::warn("{} (the LIO used what was readable)", d);
    if (lio.trajectory().empty()) {
        std::cerr << "livgm lio: no scan could be processed (" << config.lidarTopic << " and "
                  << config.imuTopic << " are needed)\n";
        return 1;
    }
    for (const auto& s : {mapping::writeTumTrajectory(out + "/trajectory.tum", lio.trajectory()),
                          mapping::writePlanesPly(out + "/voxel_planes.ply", lio.map().planes()),
                          writeStats(out + "/lio_stats.json", lio)}) {
        if (!s.isOk()) {
            std::cerr << "livgm lio: " << s.message() << "\n";
            return 1;
        }
    }
    const auto& w = lio.warnings();
    const uint64_t skipped = w.emptyScans + w.nanPoints + w.imuGaps + w.imuBackwards +
                             w.scanBackwards + w.unmatchedScans;
    if (skipped) {
        spdlog::warn(
            "lio: skipped {} empty scans, {} NaN points, {} IMU gaps, {} IMU samples and "
            "{} scans going back in time, {} unmatched scans (see lio_stats.json)",
            w.emptyScans, w.nanPoints, w.imuGaps, w.imuBackwards, w.scanBackwards,
            w.unmatchedScans);
    }
    spdlog::info("lio: {} scans, {} planes into {}", lio.scanStats().size(),
                 lio.map().planes().size(), out);
    std::cout << out << "\n";
    return 0;
}

}  // namespace

Command addLioCommand(CLI::App& app) {
    auto options = std::make_shared<LioOptions>();
    app.add_option("session", options->session, "A session folder (rig.yaml, log_NNN.mcap)")
        ->required();
    app.add_option("--out", options->out, "Output folder (default SESSION/map)");
    app.add_option("--planarity", options->planarity,
                   "Plane test: eigenvalue (lambda_min below --plane-threshold) or eta "
                   "(the paper's lambda_min / |lambda| below --eta-threshold)")
        ->capture_default_str();
    app.add_option("--plane-threshold", options->planeThreshold, "m^2")->capture_default_str();
    app.add_option("--eta-threshold", options->etaThreshold)->capture_default_str();
    app.add_option("--voxel-size", options->voxelSize, "Root voxel edge, m")->capture_default_str();
    app.add_option("--local-map-radius", options->localMapRadius,
                   "Map kept around the rig, m (0: keep everything)")
        ->capture_default_str();
    app.add_option("--downsample", options->downsample,
                   "One point per cell of this size enters the update, m")
        ->capture_default_str();
    app.add_option("--max-plane-points", options->maxPlanePoints,
                   "Points after which a plane is settled")
        ->capture_default_str();
    app.add_option("--iterations", options->iterations, "Most iterations of the update")
        ->capture_default_str();
    app.add_option("--sigma-gate", options->sigmaGate,
                   "A point matches a plane only within this many standard deviations")
        ->capture_default_str();
    app.footer(
        "Writes trajectory.tum (body frame at the end of each scan), voxel_planes.ply and "
        "lio_stats.json.");
    return [options] { return runLio(*options); };
}

}  // namespace livgm::apps
