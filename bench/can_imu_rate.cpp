// The CAN IMU driver at a bus rate above the rig's (issue 15, point 7): MM7.10 samples at
// RATE Hz (three frames each: 1000 Hz is 3 kHz of frames) on a fake CAN bus for SECONDS, read by
// the canimu driver. Reports samples sent and published (drops), and the latency from the
// sample's last frame leaving the sender to the driver publishing it, p50/p99/max. The baseline,
// in the same run: a bare reader on the same kind of bus, the latency to reading that frame.
#include <poll.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "livgm/sync/min_delay_clock.hpp"
#include "../drivers/canimu/bosch_mm_protocol.hpp"
#include "../drivers/canimu/can_imu.hpp"
#include "../drivers/canimu/fake_can_bus.hpp"

using namespace livgm;
using namespace livgm::drivers::canimu;

namespace {

struct Percentiles {
    double p50, p99, max;
};

Percentiles percentiles(std::vector<int64_t> ns) {
    if (ns.empty()) return {0, 0, 0};
    std::sort(ns.begin(), ns.end());
    const auto at = [&](double q) { return ns[std::min(ns.size() - 1, static_cast<size_t>(q * ns.size()))] * 1e-3; };
    return {at(0.5), at(0.99), ns.back() * 1e-3};
}

// Sends `count` samples at `rateHz`, recording when each sample's last frame left.
std::vector<int64_t> sendSamples(FakeCanBus& bus, int count, double rateHz) {
    std::vector<int64_t> sentAt(count);
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rateHz));
    auto next = std::chrono::steady_clock::now();
    CanImuChannels c;
    c.azG = 1, c.yawDegS = 10;
    for (int i = 0; i < count; ++i) {
        std::this_thread::sleep_until(next);
        next += period;
        for (const auto& f : encodeBoschMm(BoschMmLayout{}, c, static_cast<uint8_t>(i & 0x0F))) (void)bus.send(f);
        sentAt[i] = core::rigNow().nanoseconds();
    }
    return sentAt;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("CAN IMU driver throughput and latency on a fake CAN bus");
    double seconds = 60, rateHz = 1000;
    app.add_option("--seconds", seconds, "How long")->capture_default_str();
    app.add_option("--rate", rateHz, "Samples per second (three frames each)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    const int count = static_cast<int>(seconds * rateHz);

    // Baseline: a bare reader, every frame as soon as it can be read.
    Percentiles base;
    {
        auto bus = FakeCanBus::create("baseline").value();
        auto transport = bus->transport();
        std::vector<int64_t> readAt;
        readAt.reserve(count);
        std::atomic<bool> done{false};
        std::thread reader([&] {
            int frames = 0;
            while (!done || frames < count * 3) {
                pollfd p{transport->fd(), POLLIN, 0};
                if (::poll(&p, 1, 100) <= 0 && done) break;
                while (true) {
                    auto r = transport->receive();
                    if (!r.isOk() || !r.value()) break;
                    if (++frames % 3 == 0) readAt.push_back(core::rigNow().nanoseconds());
                }
            }
        });
        const auto sentAt = sendSamples(*bus, count, rateHz);
        done = true;
        reader.join();
        std::vector<int64_t> latency;
        for (size_t i = 0; i < std::min(sentAt.size(), readAt.size()); ++i) latency.push_back(readAt[i] - sentAt[i]);
        base = percentiles(latency);
    }

    // The driver.
    auto bus = FakeCanBus::create("bench").value();
    core::ImuDescription d;
    d.name = "imu", d.driver = "canimu", d.topic = "/imu/data", d.frameId = "imu", d.rateHz = rateHz;
    CanImu driver(d, [b = bus]() -> core::Result<std::unique_ptr<CanTransport>> { return b->transport(); },
                  std::make_shared<sync::MinDelayClock>());
    core::Bus messages;
    auto queue = messages.subscribe("bench", static_cast<size_t>(count) + 1000, 0, {"/imu/data"});
    if (!driver.configure(messages).isOk() || !driver.start().isOk()) return 1;
    const auto sentAt = sendSamples(*bus, count, rateHz);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    (void)driver.stop();
    std::vector<int64_t> publishedAt;
    while (auto m = queue->pop(std::chrono::milliseconds(0)))
        publishedAt.push_back(std::get<std::shared_ptr<const core::Imu>>(m->payload)->header.receiveTime.nanoseconds());
    std::vector<int64_t> latency;
    for (size_t i = 0; i < std::min(sentAt.size(), publishedAt.size()); ++i) latency.push_back(publishedAt[i] - sentAt[i]);
    const Percentiles p = percentiles(latency);
    const auto s = driver.status();
    std::printf("{\"seconds\": %.0f, \"samples_per_s\": %.0f, \"frames_per_s\": %.0f, \"sent\": %d, \"published\": %zu, "
                "\"dropped\": %lld, \"incomplete\": %llu, \"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, "
                "\"baseline_read_latency_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f}, \"p99_ratio_to_baseline\": %.2f}\n",
                seconds, rateHz, 3 * rateHz, count, publishedAt.size(),
                static_cast<long long>(count) - static_cast<long long>(publishedAt.size()),
                static_cast<unsigned long long>(s.incompleteSamples), p.p50, p.p99, p.max, base.p50, base.p99, base.max,
                base.p99 > 0 ? p.p99 / base.p99 : 0.0);
    return publishedAt.size() == static_cast<size_t>(count) ? 0 : 2;
}
