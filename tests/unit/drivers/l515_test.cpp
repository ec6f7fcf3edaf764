// The L515 through V4L2: the fake node against what uvcvideo and videobuf2 do (negotiation,
// buffer states, errnos, sequence numbers, unplug), discovery on a sysfs tree built on disk,
// and the l515 driver reading the fake node with the faults of a field rig; then the simulated
// L515 served through the fake to the real driver code.
#include <gtest/gtest.h>

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "../../../drivers/l515/buffer_verdict.hpp"
#include "../../../drivers/l515/fake_video_node.hpp"
#include "../../../drivers/l515/l515_discovery.hpp"
#include "../../../drivers/l515/l515_formats.hpp"
#include "../../../drivers/l515/l515_stream.hpp"
#include "../../../drivers/sim/sim_l515.hpp"
#include "livgm/recorder/log_summary.hpp"
#include "livgm/recorder/recorder.hpp"
#include "livgm/sync/min_delay_clock.hpp"

namespace livgm::drivers::l515 {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

int64_t monotonicNowNs() { return core::clockNowNs(CLOCK_MONOTONIC); }

// The least of a few back-to-back reads: one read pre-empted between its two clocks is late by
// the pre-emption, and the driver's own model keeps the least-delayed pair too.
int64_t realtimeMinusMonotonicNs() {
    int64_t least = std::numeric_limits<int64_t>::max();
    for (int i = 0; i < 8; ++i) {
        const int64_t monotonic = core::clockNowNs(CLOCK_MONOTONIC);
        least = std::min(least, core::clockNowNs(CLOCK_REALTIME) - monotonic);
    }
    return least;
}

v4l2_format pixFormat(uint32_t fourcc, uint32_t w, uint32_t h) {
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.pixelformat = fourcc, f.fmt.pix.width = w, f.fmt.pix.height = h;
    return f;
}

v4l2_buffer mmapBuffer(uint32_t index = 0) {
    v4l2_buffer b{};
    b.index = index, b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
    return b;
}

int requestBuffers(VideoDevice& d, uint32_t count, uint32_t memory = V4L2_MEMORY_MMAP) {
    v4l2_requestbuffers r{};
    r.count = count, r.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, r.memory = memory;
    return d.ioctl(VIDIOC_REQBUFS, &r);
}

int streamOn(VideoDevice& d) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    return d.ioctl(VIDIOC_STREAMON, &type);
}

TEST(FakeVideoNode, NegotiatesFormatsAsUvcvideoDoes) {
    auto node = FakeVideoNode::create(l515DepthNodeSpec("/dev/video2"));
    auto d = node->open().value();
    std::vector<uint32_t> formats = offeredFormats(*d).value();
    EXPECT_EQ(formats, (std::vector<uint32_t>{V4L2_PIX_FMT_Z16, V4L2_PIX_FMT_GREY}));
    // A size the camera lacks becomes the nearest it has; an unknown format the default one.
    auto f = pixFormat(V4L2_PIX_FMT_Z16, 800, 600);
    ASSERT_EQ(d->ioctl(VIDIOC_S_FMT, &f), 0);
    EXPECT_EQ(f.fmt.pix.width, 640u);
    EXPECT_EQ(f.fmt.pix.height, 480u);
    EXPECT_EQ(f.fmt.pix.bytesperline, 1280u);
    EXPECT_EQ(f.fmt.pix.sizeimage, 1280u * 480);
    f = pixFormat(V4L2_PIX_FMT_MJPEG, 1024, 768);
    ASSERT_EQ(d->ioctl(VIDIOC_TRY_FMT, &f), 0);
    EXPECT_EQ(f.fmt.pix.pixelformat, V4L2_PIX_FMT_Z16);
    EXPECT_EQ(f.fmt.pix.width, 1024u);
    v4l2_format current{};
    current.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    ASSERT_EQ(d->ioctl(VIDIOC_G_FMT, &current), 0);
    EXPECT_EQ(current.fmt.pix.width, 640u) << "TRY_FMT changes nothing";
    v4l2_streamparm p{};
    p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    p.parm.capture.timeperframe.numerator = 1, p.parm.capture.timeperframe.denominator = 60;
    ASSERT_EQ(d->ioctl(VIDIOC_S_PARM, &p), 0);
    EXPECT_EQ(p.parm.capture.timeperframe.denominator, 30u) << "the L515 has 30 Hz only";
    EXPECT_TRUE(p.parm.capture.capability & V4L2_CAP_TIMEPERFRAME);
    v4l2_capability caps{};
    ASSERT_EQ(d->ioctl(VIDIOC_QUERYCAP, &caps), 0);
    EXPECT_STREQ(reinterpret_cast<const char*>(caps.driver), "uvcvideo");
    EXPECT_EQ(caps.device_caps, uint32_t{V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING});
    EXPECT_EQ(d->ioctl(VIDIOC_S_CTRL, &caps), ENOTTY);
}

TEST(FakeVideoNode, RefusesWhatTheKernelRefusesWithItsErrno) {
    auto node = FakeVideoNode::create(l515DepthNodeSpec("/dev/video2"));
    auto d = node->open().value();
    auto other = node->open().value();
    auto b = mmapBuffer();
    EXPECT_EQ(d->ioctl(VIDIOC_DQBUF, &b), EINVAL) << "DQBUF before STREAMON";
    EXPECT_EQ(streamOn(*d), EINVAL) << "STREAMON without buffers";
    EXPECT_EQ(requestBuffers(*d, 4, V4L2_MEMORY_USERPTR), EINVAL);
    ASSERT_EQ(requestBuffers(*d, 2), 0);
    auto f = pixFormat(V4L2_PIX_FMT_Z16, 640, 480);
    EXPECT_EQ(d->ioctl(VIDIOC_S_FMT, &f), EBUSY) << "S_FMT with buffers allocated";
    EXPECT_EQ(other->ioctl(VIDIOC_S_FMT, &f), EBUSY) << "another handle owns the stream";
    EXPECT_EQ(requestBuffers(*other, 2), EBUSY);
    auto bad = mmapBuffer(2);
    EXPECT_EQ(d->ioctl(VIDIOC_QBUF, &bad), EINVAL) << "index past the buffers";
    ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    b = mmapBuffer();
    EXPECT_EQ(d->ioctl(VIDIOC_QBUF, &b), EINVAL) << "queued twice";
    ASSERT_EQ(streamOn(*d), 0);
    EXPECT_EQ(streamOn(*d), 0) << "STREAMON twice is no error";
    b = mmapBuffer();
    EXPECT_EQ(d->ioctl(VIDIOC_DQBUF, &b), EAGAIN) << "nothing done yet, non-blocking";
    v4l2_streamparm p{};
    p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    EXPECT_EQ(d->ioctl(VIDIOC_S_PARM, &p), EBUSY) << "S_PARM while streaming";
    EXPECT_EQ(d->poll(POLLIN, 10), 0) << "streaming, nothing done: poll waits";
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    ASSERT_EQ(d->ioctl(VIDIOC_STREAMOFF, &type), 0);
    EXPECT_EQ(d->poll(POLLIN, 10), POLLERR) << "not streaming and nothing queued";
    // Freeing the buffers gives the stream up; the other handle may then take it.
    ASSERT_EQ(requestBuffers(*d, 0), 0);
    EXPECT_EQ(other->ioctl(VIDIOC_S_FMT, &f), 0);
}

TEST(FakeVideoNode, TheSequenceCountsEveryFrameAndBrokenFramesAreFlagged) {
    auto node = FakeVideoNode::create(l515DepthNodeSpec("/dev/video2"));
    auto d = node->open().value();
    auto f = pixFormat(V4L2_PIX_FMT_Z16, 320, 240);
    ASSERT_EQ(d->ioctl(VIDIOC_S_FMT, &f), 0);
    ASSERT_EQ(requestBuffers(*d, 2), 0);
    for (uint32_t i = 0; i < 2; ++i) {
        auto b = mmapBuffer(i);
        ASSERT_EQ(d->ioctl(VIDIOC_QUERYBUF, &b), 0);
        int error = 0;
        EXPECT_NE(d->mmap(b.length, b.m.offset, error), nullptr);
        ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    }
    EXPECT_EQ(node->deliver(nullptr, 0, 0), FakeVideoNode::Delivery::NotStreaming);
    ASSERT_EQ(streamOn(*d), 0);
    const std::vector<uint8_t> frame(320 * 240 * 2, 7);
    EXPECT_EQ(node->deliver(frame.data(), frame.size(), 1'000'000), FakeVideoNode::Delivery::Delivered);
    EXPECT_EQ(node->deliver(frame.data(), frame.size() - 100, 2'000'000), FakeVideoNode::Delivery::Delivered);
    EXPECT_EQ(node->deliver(frame.data(), frame.size(), 3'000'000), FakeVideoNode::Delivery::Lost) << "no buffer queued";
    EXPECT_EQ(d->poll(POLLIN, 0), POLLIN | POLLRDNORM);
    auto b = mmapBuffer();
    ASSERT_EQ(d->ioctl(VIDIOC_DQBUF, &b), 0);
    EXPECT_EQ(b.sequence, 0u);
    EXPECT_EQ(b.bytesused, frame.size());
    EXPECT_EQ(b.timestamp.tv_usec, 1000);
    EXPECT_EQ(b.flags & (V4L2_BUF_FLAG_TIMESTAMP_MASK | V4L2_BUF_FLAG_TSTAMP_SRC_MASK),
              uint32_t{V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE});
    EXPECT_FALSE(b.flags & V4L2_BUF_FLAG_ERROR);
    ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    b = mmapBuffer();
    ASSERT_EQ(d->ioctl(VIDIOC_DQBUF, &b), 0);
    EXPECT_EQ(b.sequence, 1u);
    EXPECT_TRUE(b.flags & V4L2_BUF_FLAG_ERROR) << "a short frame is flagged";
    ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    EXPECT_EQ(node->deliver(frame.data(), frame.size(), 4'000'000), FakeVideoNode::Delivery::Delivered);
    b = mmapBuffer();
    ASSERT_EQ(d->ioctl(VIDIOC_DQBUF, &b), 0);
    EXPECT_EQ(b.sequence, 3u) << "the lost frame used up sequence 2";
}

TEST(FakeVideoNode, WithoutNodropABrokenFrameIsRequeuedAndLeavesAGap) {
    auto spec = l515DepthNodeSpec("/dev/video2");
    spec.deliverErrorFrames = false;
    auto node = FakeVideoNode::create(spec);
    auto d = node->open().value();
    auto f = pixFormat(V4L2_PIX_FMT_Z16, 320, 240);
    ASSERT_EQ(d->ioctl(VIDIOC_S_FMT, &f), 0);
    ASSERT_EQ(requestBuffers(*d, 2), 0);
    auto b = mmapBuffer();
    ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    ASSERT_EQ(streamOn(*d), 0);
    const std::vector<uint8_t> frame(320 * 240 * 2);
    EXPECT_EQ(node->deliver(frame.data(), frame.size(), 0, true), FakeVideoNode::Delivery::Lost);
    EXPECT_EQ(node->deliver(frame.data(), frame.size(), 0), FakeVideoNode::Delivery::Delivered);
    ASSERT_EQ(d->ioctl(VIDIOC_DQBUF, &b), 0);
    EXPECT_EQ(b.sequence, 1u);
}

TEST(FakeVideoNode, AnUnpluggedNodeGivesEnodevAndPollerrAndComesBackAsANewDevice) {
    auto node = FakeVideoNode::create(l515ColorNodeSpec("/dev/video10"));
    auto d = node->open().value();
    ASSERT_EQ(requestBuffers(*d, 2), 0);
    auto b = mmapBuffer();
    ASSERT_EQ(d->ioctl(VIDIOC_QBUF, &b), 0);
    ASSERT_EQ(streamOn(*d), 0);
    node->unplug();
    EXPECT_EQ(d->ioctl(VIDIOC_DQBUF, &b), ENODEV);
    EXPECT_EQ(d->poll(POLLIN, 100), POLLERR | POLLHUP | POLLPRI);
    int error = 0;
    EXPECT_EQ(d->mmap(4096, 0, error), nullptr);
    EXPECT_EQ(error, ENODEV);
    const auto reopened = node->open();
    ASSERT_FALSE(reopened.isOk());
    EXPECT_NE(reopened.status().message().find("ENOENT"), std::string::npos);
    node->replug();
    auto fresh = node->open();
    ASSERT_TRUE(fresh.isOk());
    v4l2_capability caps{};
    EXPECT_EQ(fresh.value()->ioctl(VIDIOC_QUERYCAP, &caps), 0);
    EXPECT_EQ(d->ioctl(VIDIOC_QUERYCAP, &caps), ENODEV) << "the old handle stays dead";
}

TEST(BufferVerdict, ReadsErrorFlagsShortFramesGapsWrapsAndClocks) {
    SequenceTracker sequence;
    v4l2_buffer b{};
    b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
    b.bytesused = 100, b.sequence = 0xFFFFFFFE;
    b.timestamp.tv_sec = 12, b.timestamp.tv_usec = 345678;
    auto v = inspectBuffer(b, 100, sequence);
    EXPECT_EQ(v.kind, BufferKind::Good);
    EXPECT_TRUE(v.monotonic && v.startOfFrame);
    EXPECT_EQ(v.timestampNs, 12'345'678'000);
    b.sequence = 0;  // across the 32-bit wrap, one frame lost (0xFFFFFFFF)
    v = inspectBuffer(b, 100, sequence);
    EXPECT_EQ(v.lostBefore, 1u);
    EXPECT_FALSE(v.restarted);
    b.bytesused = 99, b.sequence = 1;
    EXPECT_EQ(inspectBuffer(b, 100, sequence).kind, BufferKind::Short) << "short without the kernel's flag";
    b.flags |= V4L2_BUF_FLAG_ERROR, b.sequence = 2;
    EXPECT_EQ(inspectBuffer(b, 100, sequence).kind, BufferKind::ErrorFlagged);
    b.sequence = 0;  // the stream started over
    v = inspectBuffer(b, 100, sequence);
    EXPECT_TRUE(v.restarted);
    EXPECT_EQ(v.lostBefore, 0u);
    b.flags = V4L2_BUF_FLAG_TIMESTAMP_COPY, b.sequence = 1;
    v = inspectBuffer(b, 100, sequence);
    EXPECT_FALSE(v.monotonic);
    EXPECT_FALSE(v.startOfFrame) << "TSTAMP_SRC_EOF is 0";
    b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC, b.timestamp.tv_usec = 1'000'000;
    EXPECT_FALSE(inspectBuffer(b, 100, sequence).monotonic) << "an impossible time is no time";
}

TEST(L515Formats, DepthBecomesWholeMillimetresAndYuyvRoundTripsThroughOpenCv) {
    const std::vector<uint16_t> raw = {0, 1, 2, 4, 5, 6, 36000, 65535};
    std::vector<uint16_t> mm(raw.size());
    quarterMillimetresToMillimetres(raw.data(), mm.data(), raw.size());
    EXPECT_EQ(mm, (std::vector<uint16_t>{0, 0, 1, 1, 1, 2, 9000, 16384}));
    // Flat colours survive rgb -> YUYV (ours) -> rgb (OpenCV's) within a few levels.
    for (const std::array<uint8_t, 3> colour : {std::array<uint8_t, 3>{200, 30, 90}, {0, 0, 0}, {255, 255, 255}, {20, 140, 250}}) {
        std::vector<uint8_t> rgb(8 * 2 * 3);
        for (size_t i = 0; i < rgb.size(); i += 3) std::copy(colour.begin(), colour.end(), rgb.begin() + i);
        std::vector<uint8_t> yuyv(8 * 2 * 2);
        rgbToYuyv(rgb.data(), yuyv.data(), 8, 2);
        cv::Mat back;
        cv::cvtColor(cv::Mat(2, 8, CV_8UC2, yuyv.data()), back, cv::COLOR_YUV2RGB_YUYV);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.at<cv::Vec3b>(1, 5)[c], colour[c], 3) << "channel " << c;
    }
    EXPECT_EQ(fourccText(V4L2_PIX_FMT_Z16), "Z16 ");
}

// A sysfs tree as the kernel lays it out for a webcam and an L515 (depth interface 0 with its
// metadata node, colour interface 4 with its), written to disk.
struct FakeSysfs {
    fs::path root = fs::temp_directory_path() / ("livgm-sysfs-" + std::to_string(::getpid()));
    FakeSysfs() {
        fs::remove_all(root);
        addNode("video0", "usb:v046Dp085Bd0010dcEFdsc02dp01ic0Eisc01ip00in00", "00", 0, "WEBCAM1", "1-1");
        addNode("video2", "usb:v8086p0B64d0100dcEFdsc02dp01ic0Eisc01ip00in00", "00", 0, "f0000001", "2-1");
        addNode("video3", "usb:v8086p0B64d0100dcEFdsc02dp01ic0Eisc01ip00in00", "00", 1, "f0000001", "2-1");
        addNode("video10", "usb:v8086p0B64d0100dcEFdsc02dp01ic0Eisc01ip00in04", "04", 0, "f0000001", "2-1");
        addNode("video11", "usb:v8086p0B64d0100dcEFdsc02dp01ic0Eisc01ip00in04", "04", 1, "f0000001", "2-1");
    }
    ~FakeSysfs() { fs::remove_all(root); }
    void addNode(const std::string& node, const std::string& modalias, const std::string& interface, int index,
                 const std::string& serial, const std::string& usb) {
        const fs::path device = root / "devices" / usb;
        const fs::path intf = device / (usb + ":1." + interface);
        const fs::path real = intf / "video4linux" / node;
        fs::create_directories(real);
        std::ofstream(device / "serial") << serial << "\n";
        std::ofstream(intf / "modalias") << modalias << "\n";
        std::ofstream(intf / "bInterfaceNumber") << interface << "\n";
        std::ofstream(real / "index") << index << "\n";
        std::ofstream(real / "name") << "Intel(R) RealSense(TM) 515\n";
        fs::create_symlink(intf, real / "device");
        fs::create_directories(root / "class" / "video4linux");
        fs::create_symlink(real, root / "class" / "video4linux" / node);
    }
};

TEST(L515Discovery, FindsTheCamerasNodesThroughSysfsInNumericOrder) {
    FakeSysfs sysfs;
    const auto nodes = findL515Nodes(sysfs.root, "/dev");
    ASSERT_EQ(nodes.size(), 4u) << "the webcam is not an L515";
    EXPECT_EQ(nodes[0].devicePath, "/dev/video2");
    EXPECT_EQ(nodes[1].devicePath, "/dev/video3");
    EXPECT_EQ(nodes[2].devicePath, "/dev/video10") << "numeric order: video10 after video3";
    EXPECT_EQ(nodes[2].interfaceNumber, 4);
    EXPECT_EQ(nodes[1].index, 1);
    EXPECT_EQ(nodes[0].serial, "f0000001");
    EXPECT_EQ(nodes[0].product, 0x0b64);
    EXPECT_FALSE(parseUsbModalias("usb:v8086pXYZWd0100"));
    EXPECT_FALSE(parseUsbModalias("pci:v00008086d"));

    // The colour stream is the node that offers YUYV, asked of the nodes themselves.
    std::map<std::string, std::shared_ptr<FakeVideoNode>> nodesByPath = {
        {"/dev/video2", FakeVideoNode::create(l515DepthNodeSpec("/dev/video2"))},
        {"/dev/video10", FakeVideoNode::create(l515ColorNodeSpec("/dev/video10"))}};
    const VideoDeviceOpener open = [&](const std::string& path) -> core::Result<std::unique_ptr<VideoDevice>> {
        const auto it = nodesByPath.find(path);
        if (it == nodesByPath.end()) return core::Status(core::StatusCode::NotFound, path + ": no such node");
        return it->second->open();
    };
    auto colour = openL515Node(StreamKind::Color, "auto", "", sysfs.root, "/dev", open);
    ASSERT_TRUE(colour.isOk()) << colour.status().message();
    EXPECT_EQ(colour.value()->path(), "/dev/video10");
    auto depth = openL515Node(StreamKind::Depth, "auto", "f0000001", sysfs.root, "/dev", open);
    ASSERT_TRUE(depth.isOk()) << depth.status().message();
    EXPECT_EQ(depth.value()->path(), "/dev/video2");
    const auto otherCamera = openL515Node(StreamKind::Depth, "auto", "f0000002", sysfs.root, "/dev", open);
    ASSERT_FALSE(otherCamera.isOk());
    EXPECT_NE(otherCamera.status().message().find("serial f0000002"), std::string::npos) << otherCamera.status().message();
    EXPECT_NE(otherCamera.status().message().find("/dev/video10 (interface 4, serial f0000001)"), std::string::npos);
    const auto wrongNode = openL515Node(StreamKind::Depth, "/dev/video10", "", sysfs.root, "/dev", open);
    ASSERT_FALSE(wrongNode.isOk());
    EXPECT_NE(wrongNode.status().message().find("offers YUYV, not Z16 "), std::string::npos) << wrongNode.status().message();
    const auto none = openL515Node(StreamKind::Depth, "auto", "", (sysfs.root / "nothing").string(), "/dev", open);
    ASSERT_FALSE(none.isOk());
    EXPECT_NE(none.status().message().find("lsusb -d 8086:0b64"), std::string::npos);
}

core::CameraDescription depthStream(uint32_t w = 320, uint32_t h = 240) {
    core::CameraDescription d;
    d.name = "l515_depth";
    d.driver = "l515";
    d.topicPrefix = "/l515/depth";
    d.frameId = "l515_depth";
    d.width = w, d.height = h, d.rateHz = 30;
    d.encoding = "16UC1";
    d.intrinsics = {250, 250, 160, 120};
    d.distortion = {0, 0, 0, 0, 0};
    d.l515.lostAfterS = 0.3;
    return d;
}

// The driver on a fake node that the test feeds.
struct DriverOnFakeNode {
    std::shared_ptr<FakeVideoNode> node;
    core::Bus messages;
    std::shared_ptr<core::MessageQueue> queue = messages.subscribe("test", 100000);
    std::unique_ptr<L515Stream> driver;
    core::Status configured;

    explicit DriverOnFakeNode(const core::CameraDescription& d, FakeVideoNodeSpec spec = l515DepthNodeSpec("/dev/video2"))
        : node(FakeVideoNode::create(std::move(spec))) {
        driver = std::make_unique<L515Stream>(
            d, [n = node]() -> core::Result<std::unique_ptr<VideoDevice>> { return n->open(); },
            std::make_shared<sync::MinDelayClock>());
        configured = driver->configure(messages);
        if (configured.isOk()) {
            EXPECT_TRUE(driver->start().isOk());
        }
    }
    ~DriverOnFakeNode() { (void)driver->stop(); }

    bool waitFor(const std::function<bool(const core::CameraStatus&)>& condition, std::chrono::milliseconds limit) {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end) {
            if (condition(driver->status())) return true;
            std::this_thread::sleep_for(2ms);
        }
        return condition(driver->status());
    }
    // Sends a frame once the driver has a buffer queued (so none is lost for want of one).
    FakeVideoNode::Delivery send(const std::vector<uint8_t>& bytes, int64_t monotonicNs, bool corrupt = false) {
        for (int i = 0; i < 500 && !node->streaming(); ++i) std::this_thread::sleep_for(2ms);
        return node->deliver(bytes.data(), bytes.size(), monotonicNs, corrupt);
    }
    std::vector<std::shared_ptr<const core::Image>> images(const std::string& topic) {
        std::vector<std::shared_ptr<const core::Image>> out;
        while (auto m = queue->pop(0ms)) {
            if (m->topic == topic) out.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload));
            if (m->topic == topic.substr(0, topic.rfind('/')) + "/camera_info") ++infos;
        }
        return out;
    }
    int infos = 0;
};

std::vector<uint8_t> depthFrame(uint32_t w, uint32_t h, uint16_t raw) {
    std::vector<uint8_t> bytes(size_t{w} * h * 2);
    for (size_t i = 0; i < bytes.size(); i += 2) bytes[i] = raw & 0xFF, bytes[i + 1] = raw >> 8;
    return bytes;
}

TEST(L515Driver, PublishesDepthInMillimetresStampedFromTheBufferTime) {
    DriverOnFakeNode rig(depthStream());
    ASSERT_TRUE(rig.configured.isOk()) << rig.configured.message();
    int64_t lastStart = 0;
    for (int i = 0; i < 10; ++i) {
        lastStart = monotonicNowNs() - 5'000'000;  // the frame started 5 ms ago
        ASSERT_EQ(rig.send(depthFrame(320, 240, 6002), lastStart), FakeVideoNode::Delivery::Delivered);
        ASSERT_TRUE(rig.waitFor([&](const auto& s) { return s.frames >= uint64_t(i + 1); }, 1s));
    }
    const auto images = rig.images("/l515/depth/image_raw");
    ASSERT_EQ(images.size(), 10u);
    EXPECT_EQ(rig.infos, 10);
    const auto& image = *images.back();
    EXPECT_EQ(image.encoding, "16UC1");
    EXPECT_EQ(image.width, 320u);
    EXPECT_EQ(image.step, 640u);
    uint16_t mm;
    std::memcpy(&mm, &image.data[2 * (120 * 320 + 160)], 2);
    EXPECT_EQ(mm, 1501) << "6002 x 0.25 mm = 1500.5 mm, rounded half up";
    // The stamp is the buffer's monotonic time on the rig clock (within the clock pair's spread).
    const double errorUs = (image.header.stamp.nanoseconds() - (lastStart + realtimeMinusMonotonicNs())) * 1e-3;
    EXPECT_NEAR(errorUs, 0, 200);
    EXPECT_LT(image.header.stamp, image.header.receiveTime);
    const auto s = rig.driver->status();
    EXPECT_TRUE(s.connected);
    EXPECT_EQ(s.completed, 10u);
    EXPECT_EQ(s.missingFrames, 0u);
    EXPECT_EQ(s.lastFrameId, 9u);
    EXPECT_NE(s.device.find("depth on /dev/video2"), std::string::npos) << s.device;
}

TEST(L515Driver, ASizeTheKernelAdjustsIsAnErrorThatSaysWhatItGot) {
    DriverOnFakeNode rig(depthStream(800, 600));
    ASSERT_FALSE(rig.configured.isOk());
    EXPECT_NE(rig.configured.message().find("asked Z16  800x600, the kernel chose Z16  640x480"), std::string::npos)
        << rig.configured.message();
    DriverOnFakeNode colourOnDepth(depthStream(), l515ColorNodeSpec("/dev/video10"));
    ASSERT_FALSE(colourOnDepth.configured.isOk());
    EXPECT_NE(colourOnDepth.configured.message().find("the kernel chose YUYV"), std::string::npos)
        << colourOnDepth.configured.message();
}

TEST(L515Driver, DropsAndCountsBrokenFramesAndCountsSequenceGapsAsLost) {
    DriverOnFakeNode rig(depthStream());
    ASSERT_TRUE(rig.configured.isOk());
    const auto good = depthFrame(320, 240, 4000);
    ASSERT_EQ(rig.send(good, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_EQ(rig.send(good, monotonicNowNs(), true), FakeVideoNode::Delivery::Delivered);
    const std::vector<uint8_t> cut(good.begin(), good.begin() + 1000);
    ASSERT_EQ(rig.send(cut, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.completed >= 3; }, 1s));
    ASSERT_EQ(rig.send(good, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.frames >= 2; }, 1s));
    const auto images = rig.images("/l515/depth/image_raw");
    EXPECT_EQ(images.size(), 2u) << "neither the flagged nor the short frame is published";
    const auto s = rig.driver->status();
    EXPECT_EQ(s.aborted, 2u) << "uvcvideo flags a short frame too";
    EXPECT_EQ(s.failures, 2u);
    EXPECT_EQ(core::failedBuffers(s), 2u);

    // Without nodrop, the kernel drops the broken frames itself: the driver sees the gap.
    auto spec = l515DepthNodeSpec("/dev/video2");
    spec.deliverErrorFrames = false;
    DriverOnFakeNode strict(depthStream(), spec);
    ASSERT_TRUE(strict.configured.isOk());
    ASSERT_EQ(strict.send(good, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(strict.send(good, monotonicNowNs(), true), FakeVideoNode::Delivery::Lost);
    ASSERT_EQ(strict.send(good, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(strict.waitFor([](const auto& st) { return st.frames >= 2; }, 1s));
    EXPECT_EQ(strict.driver->status().missingFrames, 3u);
    EXPECT_EQ(strict.driver->counters().at("lost_frames"), 3u);
}

TEST(L515Driver, ANodeThatVanishesIsLostAndReopenedWhenItReturns) {
    DriverOnFakeNode rig(depthStream());
    ASSERT_TRUE(rig.configured.isOk());
    const auto frame = depthFrame(320, 240, 4000);
    ASSERT_EQ(rig.send(frame, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.frames >= 1; }, 1s));
    rig.node->unplug();
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return !s.connected; }, 1s));
    EXPECT_NE(rig.driver->lastError().find("vanished"), std::string::npos) << rig.driver->lastError();
    std::this_thread::sleep_for(1200ms);  // a reopen fails while it is gone, and says so once
    EXPECT_FALSE(rig.driver->status().connected);
    rig.node->replug();
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.connected; }, 3s));
    ASSERT_EQ(rig.send(frame, monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.frames >= 2; }, 1s));
    EXPECT_EQ(rig.driver->status().reconnects, 1u);
    EXPECT_EQ(rig.driver->status().missingFrames, 0u) << "a new stream's sequence starts over";
}

TEST(L515Driver, AStreamThatStallsIsReopened) {
    DriverOnFakeNode rig(depthStream());  // lost after 0.3 s without a frame
    ASSERT_TRUE(rig.configured.isOk());
    // The reopen follows at once, so the loss is seen in the counters and on the status topic.
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.reconnects >= 1; }, 2s));
    EXPECT_NE(rig.driver->lastError().find("no frame for 300 ms"), std::string::npos) << rig.driver->lastError();
    bool sawLoss = false;
    while (auto m = rig.queue->pop(0ms)) {
        if (m->topic != "/l515/depth/status") continue;
        const auto& status = *std::get<std::shared_ptr<const core::CameraStatus>>(m->payload);
        sawLoss |= !status.connected && status.lastError.find("lost: no frame") == 0;
    }
    EXPECT_TRUE(sawLoss) << "the status topic says the stream was lost";
    ASSERT_EQ(rig.send(depthFrame(320, 240, 4000), monotonicNowNs()), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.frames >= 1 && s.connected; }, 1s));
}

TEST(L515Driver, PublishesColourAsRgb8StampedAtTheMiddleRow) {
    core::CameraDescription d = depthStream(960, 540);
    d.name = "l515_color", d.topicPrefix = "/l515/color", d.encoding = "rgb8";
    d.shutter = "rolling", d.lineTimeUs = 20;
    DriverOnFakeNode rig(d, l515ColorNodeSpec("/dev/video10"));
    ASSERT_TRUE(rig.configured.isOk()) << rig.configured.message();
    std::vector<uint8_t> rgb(960 * 540 * 3);
    for (size_t i = 0; i < rgb.size(); i += 3) rgb[i] = 180, rgb[i + 1] = 60, rgb[i + 2] = 20;
    std::vector<uint8_t> yuyv(960 * 540 * 2);
    rgbToYuyv(rgb.data(), yuyv.data(), 960, 540);
    const int64_t start = monotonicNowNs() - 20'000'000;
    ASSERT_EQ(rig.send(yuyv, start), FakeVideoNode::Delivery::Delivered);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.frames >= 1; }, 1s));
    const auto images = rig.images("/l515/color/image_raw");
    ASSERT_EQ(images.size(), 1u);
    const auto& image = *images[0];
    EXPECT_EQ(image.encoding, "rgb8");
    EXPECT_EQ(image.step, 960u * 3);
    EXPECT_NEAR(image.data[3 * (270 * 960 + 480)], 180, 3);
    EXPECT_NEAR(image.data[3 * (270 * 960 + 480) + 1], 60, 3);
    // Start of frame + half of 540 rows x 20 us = + 5.4 ms.
    const double offsetUs = (image.header.stamp.nanoseconds() - (start + realtimeMinusMonotonicNs())) * 1e-3;
    EXPECT_NEAR(offsetUs, 5400, 200);
}

TEST(L515Driver, ItsFaultsAreEventsOfItsDeviceInTheLogSummary) {
    // The driver's status topic through the recorder into a file, read back as `livgm log info` does.
    const fs::path dir = fs::temp_directory_path() / ("livgm-l515-log-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto node = FakeVideoNode::create(l515DepthNodeSpec("/dev/video2"));
    core::Bus bus;
    recorder::RecorderOptions options;
    options.directory = dir.string();
    auto recorder = recorder::Recorder::open(options, bus.subscribe("recorder", 10000));
    ASSERT_TRUE(recorder.isOk()) << recorder.status().message();
    recorder.value()->start();
    {
        core::CameraDescription d = depthStream();
        d.l515.lostAfterS = 10;  // no stall while the test waits for the status of each second
        L515Stream driver(d, [node]() { return node->open(); }, std::make_shared<sync::MinDelayClock>());
        ASSERT_TRUE(driver.configure(bus).isOk());
        ASSERT_TRUE(driver.start().isOk());
        const auto waitFor = [&](const std::function<bool(const core::CameraStatus&)>& condition) {
            for (int i = 0; i < 1500 && !condition(driver.status()); ++i) std::this_thread::sleep_for(2ms);
            return condition(driver.status());
        };
        const auto good = depthFrame(320, 240, 4000);
        const std::vector<uint8_t> cut(good.begin(), good.begin() + 5000);
        const auto sendWhenStreaming = [&](const std::vector<uint8_t>& bytes, bool corrupt) {
            for (int i = 0; i < 500 && !node->streaming(); ++i) std::this_thread::sleep_for(2ms);
            return node->deliver(bytes.data(), bytes.size(), monotonicNowNs(), corrupt);
        };
        ASSERT_EQ(sendWhenStreaming(good, false), FakeVideoNode::Delivery::Delivered);
        ASSERT_TRUE(waitFor([](const auto& s) { return s.frames == 1; }));
        std::this_thread::sleep_for(1100ms);  // a status a second: the next one carries the faults
        ASSERT_EQ(sendWhenStreaming(good, true), FakeVideoNode::Delivery::Delivered);
        ASSERT_EQ(sendWhenStreaming(cut, false), FakeVideoNode::Delivery::Delivered);
        ASSERT_TRUE(waitFor([](const auto& s) { return s.completed == 3; }));
        std::this_thread::sleep_for(1100ms);
        node->unplug();
        ASSERT_TRUE(waitFor([](const auto& s) { return !s.connected; }));
        node->replug();
        ASSERT_TRUE(waitFor([](const auto& s) { return s.connected && s.reconnects == 1; }));
        (void)driver.stop();
    }
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto summary = recorder::summarizeLog((dir / "log_000.mcap").string());
    const auto device = std::find_if(summary.devices.begin(), summary.devices.end(),
                                     [](const auto& d) { return d.topic == "/l515/depth/status"; });
    ASSERT_NE(device, summary.devices.end());
    EXPECT_EQ(device->kind, "camera");
    EXPECT_EQ(device->reconnects, 1u);
    EXPECT_EQ(device->failedFrames, 2u) << "uvcvideo flags the short frame too";
    std::string events;
    for (const auto& e : device->events) events += e.what + "\n";
    EXPECT_NE(events.find("2 frames failed"), std::string::npos) << events;
    EXPECT_NE(events.find("CAMERA LOST: /dev/video2 vanished"), std::string::npos) << events;
    EXPECT_NE(events.rfind("connected\n"), events.find("connected\n")) << "connected again after the loss:\n" << events;
    fs::remove_all(dir);
}

TEST(SimL515, ServesTheWorldThroughTheFakeNodeToTheDriver) {
    core::WorldDescription world;
    world.trajectory = "still";
    auto made = sim::World::fromDescription(world, core::rigNow());
    ASSERT_TRUE(made.isOk()) << made.status().message();
    const core::CameraDescription d = depthStream();
    auto node = FakeVideoNode::create(l515DepthNodeSpec("/dev/sim-l515_depth"));
    sim::SimL515 camera(d, made.value(), node);
    core::Bus messages;
    auto queue = messages.subscribe("test", 1000);
    L515Stream driver(d, [node]() { return node->open(); }, std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(messages).isOk());
    ASSERT_TRUE(camera.configure(messages).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(camera.start().isOk());
    std::this_thread::sleep_for(1s);
    (void)camera.stop();
    (void)driver.stop();
    std::vector<std::shared_ptr<const core::Image>> images;
    while (auto m = queue->pop(0ms)) {
        if (m->topic == "/l515/depth/image_raw") images.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload));
    }
    ASSERT_GE(images.size(), 10u) << "30 Hz for a second, less what a busy machine skips";
    sim::SimCamera reference(d, made.value());
    for (const auto& image : images) {
        // On the camera's 30 Hz grid, within the clock model's spread.
        const int64_t sinceOrigin = (image->header.stamp - made.value()->clockOrigin()).count();
        const int64_t period = 33'333'333;
        const int64_t offGrid = std::abs(sinceOrigin - (sinceOrigin + period / 2) / period * period);
        EXPECT_LT(offGrid, 200'000) << "ns off the grid";
        // The world's depth in mm, exactly, after the camera's 0.25 mm units and back.
        const int64_t k = (sinceOrigin + period / 2) / period;
        const auto expected = reference.render(made.value()->clockOrigin() + core::Duration(k * period));
        ASSERT_EQ(image->data.size(), expected->data.size());
        EXPECT_EQ(image->data, expected->data);
    }
    EXPECT_EQ(driver.status().missingFrames, 0u);
}

}  // namespace
}  // namespace livgm::drivers::l515
