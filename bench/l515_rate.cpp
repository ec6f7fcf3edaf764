// The L515's two streams at full size through their drivers and the recorder (issue 15,
// point 7): depth 1024x768 Z16 and colour 1280x720 YUYV at 30 Hz, served by fake V4L2 nodes on
// the camera's grid for SECONDS, read by the l515 drivers (conversion to 16UC1 mm and rgb8,
// stamping) and written by the recorder to an MCAP file in OUT. Reports frames sent, published
// and written (drops at each step) and each driver's thread CPU time as a share of one core and
// as a ratio to the baseline of the same run: a bare reader of the same node that only
// dequeues, copies the frame out and requeues it.
#include <poll.h>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "../drivers/l515/fake_video_node.hpp"
#include "../drivers/l515/l515_formats.hpp"
#include "../drivers/l515/l515_stream.hpp"
#include "livgm/core/memory_policy.hpp"
#include "livgm/recorder/recorder.hpp"
#include "livgm/sync/min_delay_clock.hpp"

using namespace livgm;
using namespace livgm::drivers::l515;

namespace {

struct Stream {
    core::CameraDescription description;
    std::shared_ptr<FakeVideoNode> node;
    std::vector<std::vector<uint8_t>> frames;  // served in turn
    std::atomic<uint64_t> sent{0};
};

core::CameraDescription streamDescription(StreamKind kind) {
    core::CameraDescription d;
    const bool colour = kind == StreamKind::Color;
    d.name = colour ? "l515_color" : "l515_depth";
    d.driver = "l515";
    d.topicPrefix = colour ? "/l515/color" : "/l515/depth";
    d.frameId = d.name;
    d.width = colour ? 1280 : 1024, d.height = colour ? 720 : 768, d.rateHz = 30;
    d.encoding = colour ? "rgb8" : "16UC1";
    d.shutter = colour ? "rolling" : "global", d.lineTimeUs = colour ? 20 : 0;
    d.intrinsics = colour ? std::array<double, 4>{900, 900, 640, 360} : std::array<double, 4>{735, 735, 512, 384};
    d.distortion = {0, 0, 0, 0, 0};
    return d;
}

// A frame with content: a gradient with sensor-like noise (depth +-8 counts, colour +-4
// levels) from `seed`, so that the recorder's compression has as much work as with a scene.
std::vector<uint8_t> frameFor(StreamKind kind, uint32_t w, uint32_t h, uint32_t seed) {
    uint32_t state = seed * 2654435761u + 1;
    const auto noise = [&](int amplitude) {
        state = state * 1664525u + 1013904223u;
        return static_cast<int>((state >> 16) % (2 * amplitude + 1)) - amplitude;
    };
    if (kind == StreamKind::Depth) {
        std::vector<uint8_t> bytes(size_t{w} * h * 2);
        for (uint32_t v = 0; v < h; ++v)
            for (uint32_t u = 0; u < w; ++u) {
                const auto raw = static_cast<uint16_t>(2000 + 8 * u + 3 * v + noise(8));
                bytes[2 * (size_t{v} * w + u)] = raw & 0xFF, bytes[2 * (size_t{v} * w + u) + 1] = raw >> 8;
            }
        return bytes;
    }
    std::vector<uint8_t> rgb(size_t{w} * h * 3);
    for (size_t i = 0; i < rgb.size(); ++i)
        rgb[i] = static_cast<uint8_t>(std::clamp<int>((i / 3) % w * 200 / w + (i % 3) * 20 + 10 + noise(4), 0, 255));
    std::vector<uint8_t> yuyv(size_t{w} * h * 2);
    rgbToYuyv(rgb.data(), yuyv.data(), w, h);
    return yuyv;
}

// Delivers a stream's frame on its 30 Hz grid until `running` goes false.
void serve(Stream& s, const std::atomic<bool>& running) {
    const int64_t period = 33'333'333;
    int64_t next = (core::clockNowNs(CLOCK_MONOTONIC) / period + 1) * period;
    while (running) {
        const timespec at{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
        const auto& frame = s.frames[s.sent % s.frames.size()];
        if (s.node->deliver(frame.data(), frame.size(), next) != FakeVideoNode::Delivery::NotStreaming) ++s.sent;
        next += period;
    }
}

// The baseline: DQBUF, copy the frame out, QBUF; nothing else. Returns its thread CPU seconds.
double bareReader(Stream& s, double seconds, uint64_t& frames) {
    auto d = s.node->open().value();
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = s.description.width, f.fmt.pix.height = s.description.height;
    f.fmt.pix.pixelformat = fourccOf(*streamKindOf(s.description.encoding));
    d->ioctl(VIDIOC_S_FMT, &f);
    v4l2_requestbuffers r{};
    r.count = 4, r.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, r.memory = V4L2_MEMORY_MMAP;
    d->ioctl(VIDIOC_REQBUFS, &r);
    std::vector<void*> maps;
    for (uint32_t i = 0; i < r.count; ++i) {
        v4l2_buffer b{};
        b.index = i, b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        d->ioctl(VIDIOC_QUERYBUF, &b);
        int error = 0;
        maps.push_back(d->mmap(b.length, b.m.offset, error));
        d->ioctl(VIDIOC_QBUF, &b);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    d->ioctl(VIDIOC_STREAMON, &type);
    std::vector<uint8_t> copy(f.fmt.pix.sizeimage);
    const double cpuBefore = core::clockNowNs(CLOCK_THREAD_CPUTIME_ID) * 1e-9;
    const int64_t end = core::clockNowNs(CLOCK_MONOTONIC) + static_cast<int64_t>(seconds * 1e9);
    while (core::clockNowNs(CLOCK_MONOTONIC) < end) {
        if (!(d->poll(POLLIN, 20) & POLLIN)) continue;
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        while (d->ioctl(VIDIOC_DQBUF, &b) == 0) {
            std::memcpy(copy.data(), maps[b.index], b.bytesused);
            ++frames;
            d->ioctl(VIDIOC_QBUF, &b);
        }
    }
    return core::clockNowNs(CLOCK_THREAD_CPUTIME_ID) * 1e-9 - cpuBefore;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app("The L515's depth and colour streams through the l515 drivers and the recorder");
    double seconds = 60, baselineSeconds = 20;
    std::string out = "/tmp/livgm-l515-bench", compression = "zstd";
    app.add_option("--seconds", seconds, "How long the drivers and the recorder run")->capture_default_str();
    app.add_option("--baseline-seconds", baselineSeconds, "How long each bare reader runs")->capture_default_str();
    app.add_option("--out", out, "Where the recorder writes (removed first)")->capture_default_str();
    app.add_option("--compression", compression, "The recorder's chunk compression: zstd, lz4, none")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    core::keepLargeBuffersInHeap();
    spdlog::set_level(spdlog::level::warn);

    Stream streams[2];
    const StreamKind kinds[2] = {StreamKind::Depth, StreamKind::Color};
    for (int k = 0; k < 2; ++k) {
        streams[k].description = streamDescription(kinds[k]);
        streams[k].node = FakeVideoNode::create(kinds[k] == StreamKind::Color ? l515ColorNodeSpec("/dev/bench-color")
                                                                               : l515DepthNodeSpec("/dev/bench-depth"));
        for (uint32_t seed = 0; seed < 4; ++seed)
            streams[k].frames.push_back(frameFor(kinds[k], streams[k].description.width, streams[k].description.height, seed));
    }

    // The baselines, one stream at a time, with the same frame source.
    double baselineCpu[2];
    uint64_t baselineFrames[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        std::atomic<bool> running{true};
        std::thread source([&] { serve(streams[k], running); });
        baselineCpu[k] = bareReader(streams[k], baselineSeconds, baselineFrames[k]);
        running = false;
        source.join();
        streams[k].sent = 0;
    }

    // The drivers and the recorder.
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    core::Bus bus;
    recorder::RecorderOptions options;
    options.directory = out;
    if (!recorder::compressionFromName(compression, options.mcap.compression)) {
        std::fprintf(stderr, "--compression: not one of none, zstd, lz4\n");
        return 2;
    }
    auto queue = bus.subscribe("recorder", 16384, 512'000'000);  // livgm record's default --queue-memory
    auto recorder = recorder::Recorder::open(options, queue);
    if (!recorder.isOk()) {
        std::fprintf(stderr, "%s\n", recorder.status().message().c_str());
        return 1;
    }
    recorder.value()->start();
    std::vector<std::unique_ptr<L515Stream>> drivers;
    for (auto& s : streams) {
        drivers.push_back(std::make_unique<L515Stream>(
            s.description, [node = s.node]() { return node->open(); }, std::make_shared<sync::MinDelayClock>()));
        if (auto st = drivers.back()->configure(bus); !st.isOk()) {
            std::fprintf(stderr, "%s\n", st.message().c_str());
            return 1;
        }
        (void)drivers.back()->start();
    }
    std::atomic<bool> running{true};
    std::thread sources[2] = {std::thread([&] { serve(streams[0], running); }),
                              std::thread([&] { serve(streams[1], running); })};
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    running = false;
    for (auto& t : sources) t.join();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (auto& d : drivers) (void)d->stop();
    bus.close();
    const auto finished = recorder.value()->finish();
    const auto written = recorder.value()->counters();
    uint64_t queueDrops = 0;
    for (const auto& c : bus.subscriberCounters()) queueDrops += c.dropped;

    bool clean = finished.isOk() && queueDrops == 0;
    std::printf("{\"seconds\": %.0f, \"compression\": \"%s\", \"file_mb\": %.0f, \"queue_drops\": %llu, \"streams\": [", seconds,
                compression.c_str(), written.fileBytes / 1e6, static_cast<unsigned long long>(queueDrops));
    for (int k = 0; k < 2; ++k) {
        const auto c = drivers[k]->counters();
        const std::string topic = streams[k].description.topicPrefix + "/image_raw";
        const auto t = written.topics.find(topic);
        const uint64_t onDisk = t == written.topics.end() ? 0 : t->second.messages;
        const double cpuShare = c.at("thread_cpu_ms") * 1e-3 / seconds;
        const double baseShare = baselineCpu[k] / baselineSeconds;
        const uint64_t sent = streams[k].sent, lostNoBuffer = streams[k].node->framesLost();
        clean = clean && c.at("frames") == sent && onDisk == sent && lostNoBuffer == 0;
        std::printf("%s{\"topic\": \"%s\", \"size\": \"%ux%u\", \"sent\": %llu, \"lost_no_buffer\": %llu, "
                    "\"published\": %llu, \"lost_frames\": %llu, \"written\": %llu, \"driver_cpu_percent\": %.1f, "
                    "\"baseline_cpu_percent\": %.1f, \"cpu_ratio_to_baseline\": %.2f, \"baseline_frames\": %llu}",
                    k ? ", " : "", topic.c_str(), streams[k].description.width, streams[k].description.height,
                    static_cast<unsigned long long>(sent), static_cast<unsigned long long>(lostNoBuffer),
                    static_cast<unsigned long long>(c.at("frames")), static_cast<unsigned long long>(c.at("lost_frames")),
                    static_cast<unsigned long long>(onDisk), 100 * cpuShare, 100 * baseShare,
                    baseShare > 0 ? cpuShare / baseShare : 0.0, static_cast<unsigned long long>(baselineFrames[k]));
    }
    std::printf("]}\n");
    std::filesystem::remove_all(out);
    return clean ? 0 : 3;
}
