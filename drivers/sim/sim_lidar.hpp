// SPDX-License-Identifier: MIT
// SimLidar: an Avia-like LiDAR in the analytic world, published straight to the bus as scans
// (no protocol in between; SimAvia is the protocol-level twin).
#pragma once

#include <memory>
#include <mutex>

#include "avia_scan_model.hpp"
#include "livgm/drivers/periodic_device.hpp"

namespace livgm::drivers::sim {

class SimLidar final : public PeriodicDevice {
  public:
    SimLidar(const core::LidarDescription& description, std::shared_ptr<const World> world);

    std::map<std::string, uint64_t> counters() const override;

  private:
    void produce(core::Stamp stamp) override;

  public:
    core::Duration completionDelay() const override { return description_.scanPeriod; }

  private:
    core::LidarDescription description_;
    ScanModel model_;
    uint64_t shot_ = 0;
    mutable std::mutex countersMutex_;
    uint64_t scans_ = 0, points_ = 0;
};

}  // namespace livgm::drivers::sim
