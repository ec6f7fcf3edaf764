// SPDX-License-Identifier: MIT
#include "live_lio.hpp"

#include <pthread.h>

#include <filesystem>

#include "lio_outputs.hpp"

namespace livgm::apps {

LiveLio::LiveLio(core::Bus& bus, const core::RigDescription& rig)
    : queue_(bus.subscribe("lio", 4096, 256'000'000)), lio_(lioConfigFor(rig)) {
    thread_ = std::thread([this] {
        pthread_setname_np(pthread_self(), "lio");
        while (!queue_->closedAndEmpty()) {
            if (auto message = queue_->pop(std::chrono::milliseconds(100))) {
                const std::lock_guard<std::mutex> lock(mutex_);
                lio_.consume(*message);
            }
        }
    });
}

LiveLio::~LiveLio() {
    queue_->close();
    if (thread_.joinable()) thread_.join();
}

LiveLio::Progress LiveLio::progress() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    Progress p;
    p.trajectory = lio_.trajectory();
    p.points.points = lio_.keptPoints();
    p.points.planeIds = lio_.map().planeIdsAt(p.points.points);
    p.abandonedStarts = lio_.warnings().abandonedStarts;
    return p;
}

core::Status LiveLio::finish(const std::string& sessionDir) {
    if (thread_.joinable()) thread_.join();
    const std::string dir = sessionDir + "/map";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
        return core::Status(core::StatusCode::IoError,
                            "cannot create " + dir + ": " + ec.message());
    if (lio_.trajectory().empty()) {
        return core::Status(core::StatusCode::Unavailable,
                            "the LIO processed no scan (it needs the LiDAR and its IMU)");
    }
    return writeLioOutputs(dir, lio_, {});
}

}  // namespace livgm::apps
