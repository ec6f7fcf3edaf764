// SPDX-License-Identifier: MIT
#include "livgm/sync/sync_service.hpp"

#include <spdlog/spdlog.h>

namespace livgm::sync {
namespace {

EdgeSelection edgesOf(const std::string& name) {
    return name == "falling" ? EdgeSelection::Falling : name == "both" ? EdgeSelection::Both : EdgeSelection::Rising;
}

PulseTrainSpec trainOf(const std::string& line, const core::SyncDescription::Output& o) {
    return {line, o.line, o.rateHz, o.widthNs};
}

}  // namespace

core::Result<std::unique_ptr<SyncService>> SyncService::create(const core::SyncDescription& description) {
    if (description.cpu >= 0 && (description.cameraTrigger.enabled || description.pps.enabled)) {
        // From here on, what this thread starts (the devices, the recorder) stays off it.
        if (auto s = keepOffCpu(description.cpu); !s.isOk()) return s;
    }
    std::unique_ptr<SyncService> service(new SyncService(description));
    const bool needsChip = description.cameraTrigger.enabled || description.pps.enabled || !description.captures.empty();
    if (description.gpioChip == "fake") {
        service->fake_ = std::make_shared<FakeGpioChip>("fake-gpiochip", description.fakeLines);
        for (const auto& c : description.captures) {
            if (c.fakeSource) service->fake_->wire(*c.fakeSource, c.line);
        }
        service->activeChip_ = service->fake_.get();
    } else if (needsChip) {
        auto chip = openGpioChip(description.gpioChip);
        if (!chip.isOk()) return chip.status();
        service->chip_ = std::move(chip).value();
        service->activeChip_ = service->chip_.get();
    }
    if (description.cameraTrigger.enabled) {
        const int64_t period = 1'000'000'000 / description.cameraTrigger.rateHz;
        service->matcher_ = std::make_shared<TriggerMatcher>("camera_trigger", period);
        const auto& f = description.fakeFaults;
        if (f.lostEdges > 0 || f.duplicatedEdges > 0 || f.spuriousEdges > 0) {
            service->faults_ = std::make_unique<EdgeFaults>(f, period);
            spdlog::warn("sync: injecting faults into the camera trigger's edges: {:.1f} % lost, {:.1f} % "
                         "duplicated, {:.1f} % spurious (fake_faults in the rig file)",
                         100 * f.lostEdges, 100 * f.duplicatedEdges, 100 * f.spuriousEdges);
        }
    }
    if (description.ptp.enabled) {
        PtpMonitorSpec spec{description.ptp.uds, description.ptp.pmc, description.ptp.offsetLimitNs};
        if (auto s = PtpMonitor::validate(spec); !s.isOk()) return s;
        service->ptp_ = std::make_unique<PtpMonitor>(spec);
    }
    return service;
}

SyncService::~SyncService() {
    stop();
    if (faults_) {
        const auto c = faults_->counts();
        spdlog::info("sync: faults injected into the camera trigger's edges: {} lost, {} duplicated, {} spurious",
                     c.lost, c.duplicated, c.spurious);
    }
}

core::Status SyncService::start(core::Bus& bus) {
    bus_ = &bus;
    const auto publish = [this](const core::TriggerEvent& e) { publishEdge(e); };
    if (activeChip_) {
        GeneratorSpec spec;
        if (description_.cameraTrigger.enabled) spec.cameraTrigger = trainOf("camera_trigger", description_.cameraTrigger);
        if (description_.pps.enabled) spec.pps = trainOf("pps", description_.pps);
        if (description_.gprmc.enabled) spec.gprmc = SerialSettings{description_.gprmc.port, description_.gprmc.baud};
        spec.gprmcDelayNs = description_.gprmc.delayNs;
        spec.realtimePriority = description_.realtimePriority;
        spec.cpu = description_.cpu;
        spec.spinNs = description_.spinNs;
        generator_ = std::make_unique<EdgeGenerator>(spec, *activeChip_, publish);
        std::vector<CaptureSpec> captures;
        for (const auto& c : description_.captures) captures.push_back({c.name, c.line, edgesOf(c.edges)});
        // The fake stamps its events in CLOCK_MONOTONIC, as a kernel from 5.7 on does.
        capture_ = std::make_unique<EdgeCapture>(captures, *activeChip_, clocks_.clockFor("gpio/" + activeChip_->name()),
                                                 publish, fake_ ? CLOCK_MONOTONIC : gpioEventClock());
        // Capture first: an input wired to an output sees the output's first edge.
        if (auto s = capture_->start(); !s.isOk()) return s;
        if (auto s = generator_->start(); !s.isOk()) {
            capture_->stop();
            return s;
        }
    }
    {
        std::lock_guard lock(mutex_);
        stopping_ = false;
    }
    statusThread_ = std::thread([this] { runStatus(); });
    return core::Status::ok();
}

void SyncService::stop() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (statusThread_.joinable()) statusThread_.join();
    if (generator_) generator_->stop();
    if (capture_) capture_->stop();
}

bool SyncService::connectCameraTriggerInput(std::function<void(core::Stamp)> onRise) {
    if (!fake_ || !description_.cameraTrigger.enabled) return false;
    const unsigned line = description_.cameraTrigger.line;
    fake_->onToggle([line, onRise = std::move(onRise)](unsigned offset, const Toggle& t) {
        if (offset == line && t.high) onRise(core::Stamp::fromNanoseconds(t.realtimeNs));
    });
    return true;
}

void SyncService::publishEdge(const core::TriggerEvent& event) {
    // Only the generator's thread sends the camera trigger's edges, so faults_ needs no lock.
    if (faults_ && event.generated && event.line == "camera_trigger" && event.edge == 1) {
        for (const auto& e : faults_->apply(event)) publishOne(e);
        return;
    }
    publishOne(event);
}

void SyncService::publishOne(const core::TriggerEvent& event) {
    if (matcher_) matcher_->addEdge(event);
    bus_->publish({"/sync/trigger", std::make_shared<const core::TriggerEvent>(event)});
}

core::SyncStatus SyncService::status() const {
    core::SyncStatus s;
    s.header.stamp = core::rigNow();
    s.header.receiveTime = s.header.stamp;
    s.header.frameId = "sync";
    s.clocks = clocks_.states();
    if (generator_) {
        const auto g = generator_->counters();
        s.realtimePriority = g.realtimePriority;
        s.triggerEdges = g.triggerEdges;
        s.ppsEdges = g.ppsEdges;
        s.nmeaSentences = g.nmeaSentences;
        s.missedEdges = g.missedEdges;
        s.lastLatenessNs = g.lastLatenessNs;
        s.maxLatenessNs = g.maxLatenessNs;
        s.lastError = g.lastError;
    }
    if (capture_) {
        s.capturedEdges = capture_->captured();
        if (const auto e = capture_->lastError(); !e.empty()) s.lastError = e;
    }
    if (matcher_) {
        const auto m = matcher_->counters();
        s.framesMatched = m.matched;
        s.framesUnmatched = m.unmatched;
    }
    std::lock_guard lock(mutex_);
    s.ptpEnabled = ptp_ != nullptr;
    if (ptp_) {
        s.ptpReachable = ptpState_.reachable;
        s.ptpPortState = ptpState_.portState;
        s.ptpMasterPresent = ptpState_.masterPresent;
        s.ptpOffsetNs = ptpState_.offsetNs;
        s.ptpPathDelayNs = ptpState_.pathDelayNs;
        if (!ptpState_.problem.empty()) s.lastError = "ptp: " + ptpState_.problem;
    }
    return s;
}

void SyncService::runStatus() {
    std::string lastProblem;
    std::unique_lock lock(mutex_);
    while (!stopping_) {
        if (ptp_) {
            lock.unlock();
            const PtpState state = ptp_->poll();
            lock.lock();
            ptpState_ = state;
            if (state.problem != lastProblem) {
                if (!state.problem.empty()) spdlog::warn("sync: ptp: {}", state.problem);
                else spdlog::info("sync: ptp: port {}, {} ns from the master", state.portState, state.offsetNs);
                lastProblem = state.problem;
            }
        }
        lock.unlock();
        bus_->publish({"/sync/status", std::make_shared<const core::SyncStatus>(status())});
        lock.lock();
        wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stopping_; });
    }
}

}  // namespace livgm::sync
