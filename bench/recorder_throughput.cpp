// SPDX-License-Identifier: MIT
// How fast the recorder writes the full rig's streams, on this machine and disk.
//
//   paced: every stream of the full rig (README "Full rig data rate") at --rate-x times its real
//          rate, for --seconds; reports drops (the target: none at 3x), CPU and peak memory.
//   max:   the same mix as fast as the recorder takes it (the producers wait while its queue
//          holds more than 256 MB, so nothing is dropped): the recorder's own MB/s, which the
//          script compares with dd on the same filesystem.
//
// Frames are synthetic: a smooth scene plus sensor noise, so compression sees about what it sees
// on a real camera. Closed split files are deleted as the run goes, so a long run fits the disk.
// Prints one JSON line.
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include "livgm/core/bus.hpp"
#include "livgm/core/memory_policy.hpp"
#include "livgm/recorder/recorder.hpp"
#include "livgm/recorder/ros2_encoding.hpp"

namespace {

using namespace livgm;
using Clock = std::chrono::steady_clock;

struct Stream {
    std::string topic;
    double rateHz;
    std::function<core::Payload(uint64_t index, core::Stamp stamp)> make;
    size_t bytesPerMessage;  // CDR payload, for the offered rate
};

std::vector<uint8_t> noisyScene(uint32_t width, uint32_t height, int channels, int bytesPerValue,
                                uint32_t seed) {
    std::mt19937 random(seed);
    std::normal_distribution<float> noise(0, bytesPerValue == 2 ? 6.0f : 2.0f);
    std::vector<uint8_t> data(size_t{width} * height * channels * bytesPerValue);
    size_t at = 0;
    for (uint32_t v = 0; v < height; ++v) {
        for (uint32_t u = 0; u < width; ++u) {
            for (int c = 0; c < channels; ++c) {
                // Walls, edges and gradients: a few smooth patches at different levels.
                const float base = 60 + 50 * std::sin(u * 0.013f + c) * std::cos(v * 0.021f) +
                                   ((u / 97 + v / 61) % 3) * 30;
                if (bytesPerValue == 2) {
                    const auto mm =
                        static_cast<uint16_t>(std::max(0.0f, 1500 + base * 20 + noise(random)));
                    std::memcpy(&data[at], &mm, 2), at += 2;
                } else {
                    data[at++] =
                        static_cast<uint8_t>(std::clamp(base + noise(random), 0.0f, 255.0f));
                }
            }
        }
    }
    return data;
}

Stream imageStream(const std::string& topic, double rateHz, uint32_t w, uint32_t h,
                   const std::string& encoding, int channels, int bytesPerValue) {
    // Four distinct frames, cycled; each message still gets a fresh buffer, as from a driver.
    std::vector<std::shared_ptr<const std::vector<uint8_t>>> frames;
    for (uint32_t i = 0; i < 4; ++i) {
        frames.push_back(std::make_shared<const std::vector<uint8_t>>(
            noisyScene(w, h, channels, bytesPerValue, i + 7)));
    }
    const size_t bytes = frames[0]->size();
    return {topic, rateHz,
            [=](uint64_t index, core::Stamp stamp) -> core::Payload {
                auto image = std::make_shared<core::Image>();
                image->header.stamp = image->header.receiveTime = stamp;
                image->width = w, image->height = h, image->encoding = encoding;
                image->step = w * channels * bytesPerValue;
                image->data = *frames[index % frames.size()];
                return image;
            },
            bytes};
}

Stream imuStream(const std::string& topic, double rateHz) {
    return {topic, rateHz,
            [](uint64_t index, core::Stamp stamp) -> core::Payload {
                auto imu = std::make_shared<core::Imu>();
                imu->header.stamp = imu->header.receiveTime = stamp;
                imu->linearAcceleration = {0.1 * std::sin(index * 0.01), 0, 9.81};
                return imu;
            },
            316};
}

Stream lidarStream(double pointsPerSecond) {
    constexpr double kScanHz = 10;
    const size_t points = static_cast<size_t>(pointsPerSecond / kScanHz);
    return {"/livox/lidar", kScanHz,
            [points](uint64_t index, core::Stamp stamp) -> core::Payload {
                auto cloud = std::make_shared<core::PointCloud>();
                cloud->header.stamp = cloud->header.receiveTime = stamp;
                cloud->points.resize(points);
                std::mt19937 random(static_cast<uint32_t>(index));
                std::uniform_real_distribution<float> range(1, 30);
                for (size_t i = 0; i < points; ++i) {
                    auto& p = cloud->points[i];
                    const float r = range(random), a = i * 0.001f;
                    p.x = r * std::cos(a), p.y = r * std::sin(a), p.z = 0.1f * r;
                    p.intensity = static_cast<float>(i % 200);
                    p.line = static_cast<uint8_t>(i % 6);
                    p.offsetNs = static_cast<uint32_t>(i * 1e8 / points);
                }
                return cloud;
            },
            points* recorder::kPointStep + 200};
}

// The full rig of issue 5: Avia dual return with its IMU, the Hikrobot camera, the L515 depth
// and colour, the CAN IMU.
std::vector<Stream> fullRig() {
    return {lidarStream(480'000),
            imuStream("/livox/imu", 200),
            imageStream("/camera/image_raw", 30, 1280, 1024, "bayer_rggb8", 1, 1),
            imageStream("/l515/depth/image_raw", 30, 1024, 768, "16UC1", 1, 2),
            imageStream("/l515/color/image_raw", 30, 1280, 720, "rgb8", 3, 1),
            imuStream("/imu/data", 400)};
}

double cpuSeconds() {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    return r.ru_utime.tv_sec + r.ru_stime.tv_sec + (r.ru_utime.tv_usec + r.ru_stime.tv_usec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Recorder throughput on the full rig's streams"};
    std::string out, compression = "none", mode = "paced", fsync = "chunk";
    double seconds = 30, rateX = 3;
    app.add_option("--out", out, "Folder on the filesystem to measure")->required();
    app.add_option("--compression", compression, "none, zstd or lz4");
    app.add_option("--mode", mode, "paced or max");
    app.add_option("--fsync", fsync, "chunk, close or never (livgm record --fsync)");
    app.add_option("--seconds", seconds, "How long to run");
    app.add_option("--rate-x", rateX, "paced: multiple of the full rig's rate");
    int zstdLevel = recorder::McapWriterOptions{}.zstdLevel;
    app.add_option("--zstd-level", zstdLevel, "zstd's level (negative: its fast levels)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    core::keepLargeBuffersInHeap();  // as livgm does
    spdlog::set_level(spdlog::level::warn);

    const auto streams = fullRig();
    double offeredBytesPerSecond = 0;
    for (const auto& s : streams) offeredBytesPerSecond += s.rateHz * s.bytesPerMessage;

    std::filesystem::create_directories(out);
    core::Bus bus;
    recorder::RecorderOptions options;
    options.directory = out;
    if (!recorder::compressionFromName(compression, options.mcap.compression)) {
        std::cerr << "--compression: not one of none, zstd, lz4\n";
        return 2;
    }
    options.mcap.zstdLevel = zstdLevel;
    if (!recorder::syncPolicyFromName(fsync, options.mcap.sync)) {
        std::cerr << "--fsync: not one of chunk, close, never\n";
        return 2;
    }
    options.maxFileBytes = 1'000'000'000;
    constexpr size_t kQueueBytes = 512'000'000;  // livgm record's default --queue-memory
    auto queue = bus.subscribe("recorder", 16384, kQueueBytes);
    auto recorder = recorder::Recorder::open(options, queue);
    if (!recorder.isOk()) {
        std::cerr << recorder.status().message() << "\n";
        return 1;
    }
    const double cpuBefore = cpuSeconds();
    const auto start = Clock::now();
    recorder.value()->start();

    std::atomic<bool> running{true};
    std::vector<std::thread> producers;
    if (mode == "paced") {
        for (const auto& stream : streams) {
            producers.emplace_back([&, stream] {
                const auto period = std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(1.0 / (stream.rateHz * rateX)));
                auto next = Clock::now();
                for (uint64_t i = 0; running; ++i) {
                    std::this_thread::sleep_until(next);
                    next += period;
                    bus.publish({stream.topic, stream.make(i, core::rigNow())});
                }
            });
        }
    } else {
        // One producer steps through rig time in 1/30 s steps, publishing what each stream
        // has due, so the mix stays the rig's; it waits while the queue is half full.
        producers.emplace_back([&] {
            std::vector<uint64_t> sent(streams.size(), 0);
            for (uint64_t step = 1; running; ++step) {
                while (running && queue->bytes() > kQueueBytes / 2) {
                    std::this_thread::sleep_for(std::chrono::microseconds(200));
                }
                for (size_t k = 0; k < streams.size(); ++k) {
                    const auto due = static_cast<uint64_t>(streams[k].rateHz * step / 30.0);
                    for (; sent[k] < due; ++sent[k]) {
                        bus.publish({streams[k].topic, streams[k].make(sent[k], core::rigNow())});
                    }
                }
            }
        });
    }
    // Closed split files go as soon as they are closed, so a long run fits the disk.
    std::thread cleaner([&] {
        while (running) {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            const auto files = recorder.value()->counters().files;
            for (size_t i = 0; i + 1 < files.size(); ++i)
                std::filesystem::remove(out + "/" + files[i]);
        }
    });
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    running = false;
    for (auto& p : producers) p.join();
    cleaner.join();
    bus.close();
    const auto status = recorder.value()->finish();
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double cpu = cpuSeconds() - cpuBefore;
    const auto counters = recorder.value()->counters();
    const auto queueCounters = bus.subscriberCounters().at(0);
    uint64_t payloadBytes = 0;
    for (const auto& [topic, t] : counters.topics) payloadBytes += t.bytes;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    for (const auto& name : counters.files) std::filesystem::remove(out + "/" + name);

    std::printf(
        "{\"mode\": \"%s\", \"compression\": \"%s\", \"rate_x\": %.1f, \"seconds\": %.1f, "
        "\"full_rig_mb_s\": %.1f, \"offered_mb_s\": %.1f, \"payload_mb_s\": %.1f, "
        "\"file_mb_s\": %.1f, \"file_bytes\": %llu, \"messages\": %llu, \"drops\": %llu, "
        "\"lost\": %llu, \"cpu_percent\": %.0f, \"peak_rss_mb\": %.0f, \"peak_queue_mb\": %.0f, "
        "\"error\": \"%s\"}\n",
        mode.c_str(), compression.c_str(), mode == "paced" ? rateX : 0.0, wall,
        offeredBytesPerSecond / 1e6, mode == "paced" ? rateX * offeredBytesPerSecond / 1e6 : 0.0,
        payloadBytes / wall / 1e6, counters.fileBytes / wall / 1e6,
        static_cast<unsigned long long>(counters.fileBytes),
        static_cast<unsigned long long>(counters.messagesWritten),
        static_cast<unsigned long long>(queueCounters.dropped),
        static_cast<unsigned long long>(counters.messagesLost), 100 * cpu / wall,
        usage.ru_maxrss / 1024.0, queueCounters.peakQueuedBytes / 1e6, status.message().c_str());
    return status.isOk() ? 0 : 1;
}
