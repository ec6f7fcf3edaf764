// SPDX-License-Identifier: MIT
// livgm lio: the LiDAR-inertial odometry over a recorded (or synthetic) session. Writes the
// trajectory, the voxel map's planes and per-scan statistics into SESSION/map (or --out).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "lio_outputs.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"
#include "livgm/mapping/log/session_reader.hpp"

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
    double pointsCell = 0.1;
    int maxPlanePoints = 50;
    int iterations = 5;
    double sigmaGate = 3;
    double secondStartAfter = 8;
    std::string from = "0";  // start this far into the log
};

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
    mapping::LioConfig config = lioConfigFor(*rig);
    config.map.voxelSize = options.voxelSize;
    config.map.localMapRadius = options.localMapRadius;
    config.map.planeThreshold = options.planeThreshold;
    config.map.etaThreshold = options.etaThreshold;
    config.map.maxPointsPerPlane = options.maxPlanePoints;
    config.downsampleM = options.downsample;
    config.keptPointsCellM = options.pointsCell;
    config.maxIterations = options.iterations;
    config.map.sigmaGate = options.sigmaGate;
    config.secondStartAfterSeconds = options.secondStartAfter;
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

    const auto from = core::parseDuration(options.from);
    if (!from.isOk()) {
        std::cerr << "livgm lio: --from: " << from.status().message() << "\n";
        return 2;
    }
    mapping::LidarInertialOdometry lio(config);
    const bool tty = isatty(STDERR_FILENO) == 1;
    size_t shown = 0;
    std::vector<MemorySample> memory;
    // --from: the LIO joins the log this far after its first IMU sample or scan, as it would
    // join a rig already walking.
    std::optional<core::Stamp> startAt;
    const auto onMessage = [&](const core::Message& m) {
        if (!startAt) startAt = m.header().stamp + from.value();
        if (m.header().stamp < *startAt) return;
        lio.consume(m);
        const size_t scans = lio.scanStats().size();
        if (scans > 0 && scans % 100 == 0 && (memory.empty() || memory.back().scans != scans)) {
            const double session =
                (lio.scanStats().back().stampNs - lio.scanStats().front().stampNs) * 1e-9;
            memory.push_back({scans, session, residentMegabytes(), lio.map().rootCount()});
        }
        if (tty && scans >= shown + 10) {
            shown = scans;
            std::fprintf(stderr, "\r\033[Klio: %zu scans, %zu voxels", shown,
                         lio.map().rootCount());
        }
    };
    auto read =
        mapping::readSession(options.session, {config.lidarTopic, config.imuTopic}, onMessage);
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
    if (auto s = writeLioOutputs(out, lio, memory); !s.isOk()) {
        std::cerr << "livgm lio: " << s.message() << "\n";
        return 1;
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
    app.add_option("--from", options->from,
                   "Join the log this far in (12s, 1m): the LIO starts on a rig in motion")
        ->capture_default_str();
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
    app.add_option("--points-cell", options->pointsCell,
                   "map/points.ply keeps one registered point per cell of this size, m (0: none)")
        ->check(CLI::Range(0.0, 10.0))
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
    app.add_option("--second-start-after", options->secondStartAfter,
                   "After a still start, start again from it this long after, with the "
                   "accelerometer offset learnt meanwhile, s (0: one start)")
        ->check(CLI::Range(0.0, 60.0))
        ->capture_default_str();
    app.footer(
        "Writes trajectory.tum (body frame at the end of each scan), voxel_planes.ply and "
        "lio_stats.json.");
    return [options] { return runLio(*options); };
}

}  // namespace livgm::apps
