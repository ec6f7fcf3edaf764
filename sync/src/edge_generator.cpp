// SPDX-License-Identifier: MIT
#include "livgm/sync/edge_generator.hpp"
#include "livgm/core/stamp.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include <spdlog/spdlog.h>

#include "livgm/sync/nmea.hpp"

namespace livgm::sync {
namespace {

int64_t realtimeNs() { return core::clockNowNs(CLOCK_REALTIME); }

void sleepUntil(int64_t rigNs) {
    const timespec ts{static_cast<time_t>(rigNs / 1'000'000'000), static_cast<long>(rigNs % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace

EdgeGenerator::EdgeGenerator(GeneratorSpec spec, GpioChip& chip, Publish publish)
    : spec_(std::move(spec)), chip_(chip), publish_(std::move(publish)) {}

EdgeGenerator::~EdgeGenerator() { stop(); }

core::Status EdgeGenerator::start() {
    trains_.clear();
    for (const auto* spec : {spec_.cameraTrigger ? &*spec_.cameraTrigger : nullptr, spec_.pps ? &*spec_.pps : nullptr}) {
        if (!spec) continue;
        if (auto s = validate(*spec); !s.isOk()) return s;
        auto line = chip_.requestOutput(spec->offset, "livgm-" + spec->line);
        if (!line.isOk()) return core::Status(line.status().code(), spec->line + ": " + line.status().message());
        trains_.push_back({PulseTrain(*spec), std::move(line).value()});
        if (auto s = trains_.back().output->set(false); !s.isOk()) return s;
    }
    if (spec_.gprmc) {
        if (!spec_.pps) {
            return core::Status(core::StatusCode::InvalidInput,
                                "gprmc: a GPRMC sentence names the second of a PPS edge; configure `pps:` too");
        }
        auto port = SerialPort::open(*spec_.gprmc);
        if (!port.isOk()) return port.status();
        serial_.emplace(std::move(port).value());
    }
    if (trains_.empty()) return core::Status::ok();
    stop_ = false;
    thread_ = std::thread([this] { run(); });
    return core::Status::ok();
}

void EdgeGenerator::stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    for (auto& t : trains_) {
        // Leave no line high: a camera would see one long exposure, the Avia a wrong second.
        if (t.high && t.output->set(false).isOk()) t.high = false;
    }
}

GeneratorCounters EdgeGenerator::counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
}

core::Status keepOffCpu(int cpu) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
        return core::Status(core::StatusCode::IoError, std::string("sched_getaffinity: ") + std::strerror(errno));
    }
    if (cpu < 0 || cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed)) {
        return core::Status(core::StatusCode::InvalidInput,
                            "sync.cpu: CPU " + std::to_string(cpu) + " is not one this process may run on (" +
                                std::to_string(CPU_COUNT(&allowed)) + " allowed; see nproc or the unit's CPUAffinity)");
    }
    CPU_CLR(cpu, &allowed);
    if (CPU_COUNT(&allowed) == 0) {
        return core::Status(core::StatusCode::InvalidInput,
                            "sync.cpu: CPU " + std::to_string(cpu) + " is the only one this process may run on, "
                            "so the rest of it cannot be kept off it: leave sync.cpu out");
    }
    if (sched_setaffinity(0, sizeof allowed, &allowed) != 0) {
        return core::Status(core::StatusCode::IoError, std::string("sched_setaffinity: ") + std::strerror(errno));
    }
    return core::Status::ok();
}

void EdgeGenerator::raisePriority() {
    // The default 50 us timer slack of a normal thread would be the whole jitter budget.
    prctl(PR_SET_TIMERSLACK, 1UL);
    if (spec_.cpu >= 0) {
        cpu_set_t own;
        CPU_ZERO(&own);
        CPU_SET(spec_.cpu, &own);
        const int rc = pthread_setaffinity_np(pthread_self(), sizeof own, &own);
        std::lock_guard lock(mutex_);
        counters_.cpu = rc == 0 ? spec_.cpu : -1;
        if (rc == 0) {
            spdlog::info("sync: edge generator runs on CPU {}", spec_.cpu);
        } else {
            spdlog::warn("sync: cannot keep the edge generator to CPU {} ({}): it runs where the kernel puts it",
                         spec_.cpu, std::strerror(rc));
        }
    }
    if (spec_.realtimePriority <= 0) {
        spdlog::info("sync: edge generator at normal priority (realtime_priority: 0)");
        return;
    }
    sched_param param{};
    param.sched_priority = spec_.realtimePriority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    std::lock_guard lock(mutex_);
    counters_.realtimePriority = rc == 0;
    if (rc == 0) {
        spdlog::info("sync: edge generator runs at SCHED_FIFO priority {}", spec_.realtimePriority);
    } else {
        spdlog::warn("sync: SCHED_FIFO refused ({}): the edge generator runs at normal priority, expect more "
                     "jitter (give the service CAP_SYS_NICE or LimitRTPRIO)",
                     std::strerror(rc));
    }
}

void EdgeGenerator::run() {
    raisePriority();
    // Start one edge ahead, so the first edge is never late by the start itself.
    const int64_t start = realtimeNs() + 2'000'000;
    for (auto& t : trains_) t.index = t.train.firstEdgeAtOrAfter(start);
    std::optional<int64_t> nmeaAt;
    int64_t nmeaSecond = 0;
    while (!stop_) {
        // The next thing to do: a rising edge, a falling edge or the sentence after a PPS.
        Train* next = nullptr;
        int64_t when = INT64_MAX;
        for (auto& t : trains_) {
            const int64_t rise = t.train.risingEdge(t.index);
            const int64_t at = t.high ? t.fallAt : rise;
            if (at < when) when = at, next = &t;
        }
        const int64_t sentenceAt = nmeaAt.value_or(INT64_MAX);
        const bool sentence = sentenceAt < when;
        if (sentence) when = sentenceAt;
        // Wake at most every 100 ms to notice stop().
        const int64_t now = realtimeNs();
        if (when - now > 100'000'000) {
            sleepUntil(now + 100'000'000);
            continue;
        }
        if (sentence) {
            sleepUntil(when);
            const auto s = serial_->write(gprmcSentence(nmeaSecond));
            std::lock_guard lock(mutex_);
            if (s.isOk()) {
                ++counters_.nmeaSentences;
            } else {
                if (counters_.nmeaFailures++ == 0) spdlog::warn("sync: {}", s.message());
                counters_.lastError = s.message();
            }
            nmeaAt.reset();
            continue;
        }
        sleepUntil(when - spec_.spinNs);
        while (realtimeNs() < when) {
        }
        const bool wasHigh = next->high;
        fire(*next, when);
        if (!wasHigh && serial_ && spec_.pps && next->train.spec().line == spec_.pps->line) {
            nmeaSecond = when, nmeaAt = when + spec_.gprmcDelayNs;
        }
    }
}

void EdgeGenerator::fire(Train& t, int64_t plannedNs) {
    const bool rising = !t.high;
    // An edge more than half a period late (the clock was stepped forward, or the thread was
    // starved) is not made up: the train goes on from the next edge due.
    const int64_t period = 1'000'000'000 / t.train.spec().rateHz;
    if (rising && realtimeNs() - plannedNs > period / 2) {
        const int64_t resume = t.train.firstEdgeAtOrAfter(realtimeNs());
        std::lock_guard lock(mutex_);
        counters_.missedEdges += static_cast<uint64_t>(resume - t.index);
        t.index = resume;
        return;
    }
    // The line changes somewhere inside set(): its midpoint is the edge, within half its length.
    const int64_t before = realtimeNs();
    const auto status = t.output->set(rising);
    const int64_t actual = before + (realtimeNs() - before) / 2;
    if (!status.isOk()) {
        std::lock_guard lock(mutex_);
        counters_.lastError = status.message();
    }
    t.high = rising;
    // The width is kept from the edge as it happened: a late rise must not shorten the pulse
    // below what the camera needs to see it.
    if (rising) ++t.index, t.fallAt = actual + t.train.spec().widthNs;
    core::TriggerEvent event;
    event.header.stamp = core::Stamp::fromNanoseconds(actual);
    event.header.receiveTime = event.header.stamp;
    event.header.frameId = t.train.spec().line;
    event.line = t.train.spec().line;
    event.edge = static_cast<uint8_t>(rising ? Edge::Rising : Edge::Falling);
    event.sequence = rising ? ++t.risingSequence : ++t.fallingSequence;
    event.rawTimeNs = plannedNs;
    event.generated = true;
    if (rising) {
        std::lock_guard lock(mutex_);
        const bool pps = spec_.pps && t.train.spec().line == spec_.pps->line;
        ++(pps ? counters_.ppsEdges : counters_.triggerEdges);
        counters_.lastLatenessNs = actual - plannedNs;
        counters_.maxLatenessNs = std::max(counters_.maxLatenessNs, actual - plannedNs);
    }
    publish_(event);
}

}  // namespace livgm::sync
