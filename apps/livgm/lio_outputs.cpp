// SPDX-License-Identifier: MIT
#include "lio_outputs.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "livgm/core/json_writer.hpp"
#include "livgm/core/units.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"
#include "livgm/mapping/voxelmap/plane_ply.hpp"
#include "livgm/sim/world.hpp"

namespace livgm::apps {
namespace {

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))];
}

core::Status writeStats(const std::string& path, const mapping::LidarInertialOdometry& lio,
                        const std::vector<MemorySample>& memory) {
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
        .field("map_roots", uint64_t{lio.map().rootCount()});
    // The IMU's offsets as the filter last had them, in the IMU's frame and the data sheets'
    // units: a field check of the IMU (a BMI088 is typically within 1 °/s and 20 mg).
    const auto three = [&j](const Eigen::Vector3d& v, double unit) {
        j.beginArray();
        for (int k = 0; k < 3; ++k) j.value(v[k] / unit);
        j.endArray();
    };
    j.key("imu_bias");
    if (const mapping::NavState* x = lio.state()) {
        j.beginObject().key("gyro_deg_s");
        three(x->gyroBias, core::kDegree);
        j.key("accel_mg");
        three(x->accelBias, core::kMilliG);
        j.endObject();
    } else {
        j.null();
    }
    j.endObject();
    j.key("warnings")
        .beginObject()
        .field("empty_scans", w.emptyScans)
        .field("nan_points", w.nanPoints)
        .field("imu_gaps", w.imuGaps)
        .field("imu_backwards", w.imuBackwards)
        .field("scan_backwards", w.scanBackwards)
        .field("scans_before_initialisation", w.scansWithoutImu)
        .field("unmatched_scans", w.unmatchedScans)
        .field("moving_start", w.movingStart)
        .field("started_from_scans", w.startedFromScans)
        .field("bootstrap_failure", w.bootstrapFailure)
        .field("start_retries", w.startRetries)
        .field("abandoned_starts", w.abandonedStarts)
        .field("abandoned_why", w.abandonedWhy)
        .endObject();
    // null: one start (a moving one, or the session ended first, or --second-start-after 0).
    j.key("second_start");
    if (const auto& second = lio.secondStart()) {
        j.beginObject().key("first_start_accel_bias_mg");
        three(second->firstStartAccelBiasMg, 1);
        j.field("replayed_s", second->replayedSeconds)
            .field("replay_ms", second->milliseconds)
            .endObject();
    } else {
        j.null();
    }
    j.key("memory").beginArray();
    for (const auto& m : memory) {
        j.beginObject()
            .field("scans", uint64_t{m.scans})
            .field("session_s", m.sessionSeconds)
            .field("resident_mb", m.residentMb)
            .field("map_roots", uint64_t{m.mapRoots})
            .endObject();
    }
    j.endArray();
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

}  // namespace

double residentMegabytes() {
    long pages = 0, resident = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

mapping::LioConfig lioConfigFor(const core::RigDescription& rig) {
    const auto& lidar = rig.lidars.front();
    mapping::LioConfig config;
    config.lidarTopic = lidar.topicPrefix + "/lidar";
    config.imuTopic = lidar.topicPrefix + "/imu";
    // The built-in IMU sits with the LiDAR (the simulator puts it at the LiDAR's extrinsic).
    config.bodyFromImu = sim::toIsometry(lidar.extrinsic);
    config.rangeSigmaM = std::max(0.01, lidar.rangeNoiseM);
    return config;
}

core::Status writeLioOutputs(const std::string& dir, const mapping::LidarInertialOdometry& lio,
                             const std::vector<MemorySample>& memory) {
    for (const auto& s : {mapping::writeTumTrajectory(dir + "/trajectory.tum", lio.trajectory()),
                          mapping::writePlanesPly(dir + "/voxel_planes.ply", lio.map().planes()),
                          mapping::writePlanePointsPly(dir + "/points.ply", lio.keptPoints(),
                                                       lio.map().planeIdsAt(lio.keptPoints())),
                          writeStats(dir + "/lio_stats.json", lio, memory)}) {
        if (!s.isOk()) return s;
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
    if (w.startedFromScans) {
        spdlog::info(
            "lio: the rig was moving at the start (not still within {:.1f} s): its speed and "
            "tilt came from the first scans registered to each other",
            lio.config().maxWaitForStillSeconds);
        if (w.startRetries) {
            spdlog::info(
                "lio: the start waited {:.1f} s more for scans that fix every direction "
                "(the last that did not: {})",
                w.startRetries * lio.config().movingStartRetrySeconds, w.bootstrapFailure);
        }
        if (w.abandonedStarts) {
            spdlog::info("lio: {} start(s) from motion abandoned and made again from the scans after ({}); "
                         "the trajectory begins with the last",
                         w.abandonedStarts, w.abandonedWhy);
        }
    } else if (w.movingStart) {
        spdlog::warn(
            "lio: the rig was not still at the start (none of the first {:.1f} s) and its first "
            "scans gave no start ({}), so its speed and tilt were guessed from the IMU and the "
            "trajectory may be wrong from the start: hold the rig still for a moment (0.1 s is "
            "enough) before walking off",
            lio.config().maxWaitForStillSeconds, w.bootstrapFailure);
    }
    return core::Status::ok();
}

}  // namespace livgm::apps
