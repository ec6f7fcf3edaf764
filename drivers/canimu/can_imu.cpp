// SPDX-License-Identifier: MIT
#include "can_imu.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <cmath>

namespace livgm::drivers::canimu {

using core::Status;
using core::StatusCode;

namespace {

constexpr auto kReopenPeriod = std::chrono::seconds(1);

}  // namespace

std::string statusTopicFor(const std::string& topic) {
    const auto slash = topic.find_last_of('/');
    if (slash == std::string::npos || slash == 0) return topic + "/status";
    return topic.substr(0, slash) + "/status";
}

CanImu::CanImu(const core::ImuDescription& description, CanTransportOpener open,
               std::shared_ptr<core::ClockModel> clock)
    : StatusThreadDevice(statusTopicFor(description.topic)),
      description_(description),
      open_(std::move(open)),
      clock_(std::move(clock)),
      protocol_(makeCanImuProtocol(description.can)),
      axes_(axisMappingOf(description.can)) {
    status_.header.frameId = description.frameId;
    status_.device = description.can.interface + " " + description.can.protocol;
    status_.busState = busState_.state();
    status_.temperatureC = NAN;
}

CanImu::~CanImu() { (void)stop(); }

Status CanImu::openBus() {
    auto opened = open_();
    if (!opened.isOk()) return opened.status();
    auto transport = std::move(opened).value();
    // Only the preset's standard IDs (the mask takes in the EFF and RTR bits, so an extended or
    // remote frame of the same number stays out), and the error classes the state needs.
    std::vector<can_filter> filters;
    for (uint32_t id : protocol_->ids()) filters.push_back({id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    if (auto s = transport->setFilters(filters, watchedErrorClasses()); !s.isOk()) return s;
    transport_ = std::move(transport);
    return Status::ok();
}

Status CanImu::configure(core::Bus& bus) {
    bus_ = &bus;
    if (auto s = openBus(); !s.isOk()) return s;
    spdlog::info("{}: {} on {} (the interface must run at {} bit/s: systemd-networkd's [CAN] BitRate=)", name(),
                 description_.can.protocol, transport_->name(), description_.can.bitrate);
    state_ = DeviceState::Configured;
    return Status::ok();
}

void CanImu::run() {
    const auto silence = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(description_.can.lostAfterPeriods / description_.rateHz));
    publishStatus(true);
    while (!stop_) {
        const auto now = std::chrono::steady_clock::now();
        if (!transport_) {
            if (now >= nextOpen_) {
                nextOpen_ = now + kReopenPeriod;
                if (openBus().isOk()) {
                    spdlog::info("{}: {} is back", name(), description_.can.interface);
                    lastFrame_ = now;
                }
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            publishStatus(false);
            continue;
        }
        pollfd p{transport_->fd(), POLLIN, 0};
        ::poll(&p, 1, 20);
        drain();
        bool connected;
        {
            std::lock_guard lock(statusMutex_);
            connected = status_.connected;
        }
        if (connected && std::chrono::steady_clock::now() - lastFrame_ > silence) {
            lose("no frame for " +
                 std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(silence).count()) +
                 " ms (" + std::to_string(static_cast<int>(description_.can.lostAfterPeriods)) +
                 " sample periods): check the IMU's power and the CAN cable");
        }
        publishStatus(false);
    }
}

void CanImu::drain() {
    while (transport_) {
        auto next = transport_->receive();
        if (!next.isOk()) {
            if (next.status().code() == StatusCode::Corrupt) {
                std::lock_guard lock(statusMutex_);
                ++status_.unknownFrames;
                status_.lastError = next.status().message();
                continue;
            }
            transport_.reset();
            nextOpen_ = std::chrono::steady_clock::now() + kReopenPeriod;
            lose(next.status().message());
            return;
        }
        if (!next.value()) return;
        const ReceivedCanFrame& r = *next.value();
        lastFrame_ = std::chrono::steady_clock::now();
        if (r.frame.can_id & CAN_ERR_FLAG) {
            const std::string change = busState_.onErrorFrame(r.frame);
            {
                std::lock_guard lock(statusMutex_);
                status_.errorFrames = busState_.errorFrames(), status_.busOffs = busState_.busOffs();
                status_.restarts = busState_.restarts(), status_.overflows = busState_.overflows();
                status_.busState = busState_.state();
                if (busState_.busOff()) status_.lastError = description_.can.interface + ": " + change;
            }
            if (!change.empty()) {
                spdlog::warn("{}: {}: {}", name(), description_.can.interface, change);
                publishStatus(true);
            }
            continue;
        }
        onDataFrame(r);
    }
}

void CanImu::onDataFrame(const ReceivedCanFrame& r) {
    busState_.onDataFrame();
    const int64_t received = r.receiveTimeNs != 0 ? r.receiveTimeNs : core::rigNow().nanoseconds();
    bool reconnected = false;
    CanImuChannels sample;
    const FrameOutcome outcome = protocol_->accept(r.frame, received, sample);
    {
        std::lock_guard lock(statusMutex_);
        reconnected = !status_.connected;
        status_.connected = true;
        status_.busState = busState_.state();
        status_.lastReceiveTimeNs = received;
        switch (outcome) {
            case FrameOutcome::UnknownId: ++status_.unknownFrames; break;
            case FrameOutcome::WrongLength: ++status_.wrongLengthFrames, ++status_.incompleteSamples; break;
            case FrameOutcome::Incomplete: ++status_.frames, ++status_.incompleteSamples; break;
            case FrameOutcome::Discarded: ++status_.frames; break;
            case FrameOutcome::AllZero: ++status_.frames, ++status_.zeroSamples; break;
            case FrameOutcome::Partial:
            case FrameOutcome::Sample: ++status_.frames; break;
        }
    }
    if (reconnected) {
        spdlog::info("{}: frames arriving on {}", name(), description_.can.interface);
        publishStatus(true);
    }
    if (outcome == FrameOutcome::Sample) publishSample(sample);
}

int64_t CanImu::sampleTime(const CanImuChannels& s) {
    // The sensor's clock is its sample count: samples leave it on its own period, and the
    // kernel's receive time is that moment plus a delay that is never negative. So the count
    // (unwrapped from the 4-bit counter, the receive times settling how many wraps a gap held)
    // is the device time of a min-delay clock model, which takes out the jitter of the bus
    // and of the host's scheduling.
    const int64_t periodNs = std::llround(1e9 / description_.rateHz);
    if (!sampleIndex_) {
        sampleIndex_ = 0;
    } else {
        const int64_t periods = std::max<int64_t>(1, std::llround(double(s.firstFrameNs - lastSampleNs_) / periodNs));
        int64_t step = periods;
        if (s.hasPitch) {  // the MM7.10 counts its samples; the MM5.10 documents no counter
            step = (s.counter - lastCounter_) & 0x0F;
            if (step == 0) step = 16;
            step += 16 * std::max<int64_t>(0, std::llround(double(periods - step) / 16));
        }
        *sampleIndex_ += step;
    }
    lastCounter_ = s.counter;
    lastSampleNs_ = s.firstFrameNs;
    const int64_t deviceNs = *sampleIndex_ * periodNs;
    clock_->observe(deviceNs, core::Stamp::fromNanoseconds(s.firstFrameNs));
    return deviceNs;
}

void CanImu::publishSample(const CanImuChannels& s) {
    const int64_t deviceNs = sampleTime(s);
    // Unavailable or a failed signal: the values mean nothing. Initialising: published, with
    // covariances of -1 ("no estimate") so that consumers can tell.
    const bool failed = s.status & (kImuUnavailable | kImuSignalFailure);
    const bool initialising = s.status & kImuInitialising;
    {
        std::lock_guard lock(statusMutex_);
        status_.lastStatusBits = s.status;
        status_.temperatureC = s.temperatureC;
        if (failed || initialising) ++status_.flaggedSamples;
    }
    if (failed) return;
    const auto stamp = clock_->toRig(deviceNs);
    if (!stamp) return;
    auto imu = std::make_shared<core::Imu>();
    imu->header.stamp = *stamp;
    imu->header.receiveTime = core::rigNow();
    imu->header.frameId = description_.frameId;
    const ImuFrameReading r = toImuFrame(axes_, s);
    imu->angularVelocity = {r.gyroRadS[0], r.gyroRadS[1], r.gyroRadS[2]};
    imu->linearAcceleration = {r.accelMS2[0], r.accelMS2[1], r.accelMS2[2]};
    // White noise of the rig file's densities at the sample rate.
    const double gyroSigma = description_.gyroNoise * std::sqrt(description_.rateHz);
    const double accelSigma = description_.accelNoise * std::sqrt(description_.rateHz);
    for (int i = 0; i < 3; ++i) {
        imu->angularVelocityCovariance[i * 4] = gyroSigma * gyroSigma;
        imu->linearAccelerationCovariance[i * 4] = accelSigma * accelSigma;
        // An axis the sensor does not measure (the MM5.10's pitch rate) has no estimate.
        if (axes_.gyro[i].channel == ImuChannel::None) imu->angularVelocityCovariance[i * 4] = -1;
    }
    if (initialising) imu->angularVelocityCovariance[0] = imu->linearAccelerationCovariance[0] = -1;
    {
        std::lock_guard lock(statusMutex_);
        ++status_.samples;
    }
    bus_->publish({description_.topic, std::move(imu)});
}

void CanImu::lose(const std::string& why) {
    {
        // A loss is the step from connected to not; a reopen that fails the same way again is
        // nothing new.
        std::lock_guard lock(statusMutex_);
        if (!status_.connected && status_.lastError == why) return;
        if (status_.connected) ++status_.lostLinks;
        status_.connected = false;
        status_.lastError = why;
    }
    spdlog::warn("{}: lost: {}", name(), why);
    clock_->reset();
    sampleIndex_.reset();
    publishStatus(true);
}

std::map<std::string, uint64_t> CanImu::counters() const {
    const core::ImuStatus s = status();
    return {{"samples", s.samples},           {"frames", s.frames},
            {"incomplete_samples", s.incompleteSamples}, {"wrong_length_frames", s.wrongLengthFrames},
            {"unknown_frames", s.unknownFrames}, {"zero_samples", s.zeroSamples},
            {"flagged_samples", s.flaggedSamples}, {"error_frames", s.errorFrames},
            {"bus_offs", s.busOffs},          {"restarts", s.restarts},
            {"lost_links", s.lostLinks}};
}

std::string CanImu::lastError() const { return status().lastError; }

}  // namespace livgm::drivers::canimu
