// SPDX-License-Identifier: MIT
// The sync service's software trigger on this machine: each rising edge's measured time minus
// its schedule, from the same EdgeGenerator that drives the rig's GPIO line. The line here is
// one that does nothing (this machine has no GPIO), so the figure is the host's scheduling and
// clock, not a GPIO controller's latency; on the rig add the chip's ioctl (a few microseconds).
//   trigger_jitter [--seconds 600] [--rate 30] [--priority 80|0] [--spin-us 500] [--cpu N] [--label NAME]
// Prints one line: label, edges, missed, p50, p99 and max lateness in microseconds.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <mutex>
#include <thread>

#include "livgm/sync/edge_generator.hpp"

namespace {

using namespace livgm;

class NullLine : public sync::GpioOutputLine {
  public:
    core::Status set(bool) override { return core::Status::ok(); }
};

class NullChip : public sync::GpioChip {
  public:
    std::string name() const override { return "null"; }
    unsigned lines() const override { return 64; }
    core::Result<std::unique_ptr<sync::GpioOutputLine>> requestOutput(unsigned, const std::string&) override {
        return std::unique_ptr<sync::GpioOutputLine>(std::make_unique<NullLine>());
    }
    core::Result<std::unique_ptr<sync::GpioEventLine>> requestEvents(unsigned, sync::EdgeSelection,
                                                                    const std::string&) override {
        return core::Status(core::StatusCode::Unavailable, "the null chip has no inputs");
    }
};

double percentile(std::vector<int64_t> v, double p) {
    if (v.empty()) return 0;
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return static_cast<double>(v[k]) / 1e3;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("Software trigger lateness: measured edge time minus schedule");
    double seconds = 600;
    unsigned rate = 30;
    int priority = 80;
    int spinUs = 500;
    std::string label = "run";
    app.add_option("--seconds", seconds);
    app.add_option("--rate", rate);
    app.add_option("--priority", priority, "SCHED_FIFO priority (0: normal priority)");
    app.add_option("--spin-us", spinUs, "poll the clock this long before each edge");
    int cpu = -1;
    app.add_option("--cpu", cpu, "keep the generator to this CPU and the rest of this process off it (sync.cpu)");
    app.add_option("--label", label);
    CLI11_PARSE(app, argc, argv);

    NullChip chip;
    std::mutex mutex;
    std::vector<int64_t> lateness;
    sync::GeneratorSpec spec;
    spec.cameraTrigger = sync::PulseTrainSpec{"camera_trigger", 0, rate, 1'000'000};
    spec.realtimePriority = priority;
    spec.spinNs = int64_t{spinUs} * 1000;
    spec.cpu = cpu;
    if (cpu >= 0) {
        if (auto s = sync::keepOffCpu(cpu); !s.isOk()) {
            std::fprintf(stderr, "trigger_jitter: %s\n", s.message().c_str());
            return 2;
        }
    }
    sync::EdgeGenerator generator(spec, chip, [&](const core::TriggerEvent& e) {
        if (e.edge != 1) return;
        std::lock_guard lock(mutex);
        lateness.push_back(e.header.stamp.nanoseconds() - e.rawTimeNs);
    });
    if (auto s = generator.start(); !s.isOk()) {
        std::fprintf(stderr, "trigger_jitter: %s\n", s.message().c_str());
        return 1;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    generator.stop();
    const auto c = generator.counters();
    std::lock_guard lock(mutex);
    std::printf("%-28s fifo=%d cpu=%d edges=%zu missed=%llu p50=%.1f us p99=%.1f us max=%.1f us\n", label.c_str(),
                c.realtimePriority ? 1 : 0, c.cpu, lateness.size(), static_cast<unsigned long long>(c.missedEdges),
                percentile(lateness, 0.5), percentile(lateness, 0.99), percentile(lateness, 1.0));
    return 0;
}
