// SPDX-License-Identifier: MIT
// PeriodicDevice: the state machine and thread of a device that produces one sample per period
// on a fixed time grid. The simulated twins use it; a real driver owns its own I/O loop.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "livgm/core/stamp.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

// The sample period of a device running at `rateHz`, rounded to the nanosecond.
core::Duration periodOf(double rateHz);

class PeriodicDevice : public Device {
  public:
    PeriodicDevice(std::string name, core::Duration period, core::Stamp gridOrigin);
    ~PeriodicDevice() override;

    const std::string& name() const override { return name_; }
    core::Status configure(core::Bus& bus) override;
    core::Status start() override;
    core::Status stop() override;
    DeviceState state() const override { return state_.load(); }

    // Produces the sample of `stamp` now, on the caller's thread, instead of waiting for its
    // time: for replay and offline generation faster than real time, and for tests. The
    // device must be configured and not running.
    core::Status produceAt(core::Stamp stamp);

    core::Duration period() const { return period_; }
    core::Stamp gridOrigin() const { return gridOrigin_; }
    // How long after its stamp a sample is complete: a LiDAR scan is stamped at its first
    // point but exists only once its last point is measured.
    virtual core::Duration completionDelay() const { return core::Duration(0); }

  protected:
    // Called on the device thread once per grid point, in real time. `stamp` is the sample's
    // measurement time on the rig clock; publish through bus().
    virtual void produce(core::Stamp stamp) = 0;
    // The receive time of the sample of `stamp`: the rig clock when running live; stamp plus
    // completion delay when produced off the clock, so offline sessions are repeatable.
    core::Stamp receiveTimeFor(core::Stamp stamp) const;
    core::Bus& bus() { return *bus_; }

  private:
    void run();

    const std::string name_;
    const core::Duration period_;
    const core::Stamp gridOrigin_;
    core::Bus* bus_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stopRequested_ = false;
    std::atomic<bool> offline_{false};
};

}  // namespace livgm::drivers
