// The Aravis camera driver against a camera nobody here wrote: Aravis's own fake GigE Vision
// camera (arv-fake-gv-camera-0.8, Debian aravis-tools) on 127.0.0.1, over real GVCP and GVSP.
// Opened by address: plain discovery would broadcast out of every interface.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "livgm/sync/min_delay_clock.hpp"
#include "../../drivers/camera/aravis_camera.hpp"

extern char** environ;

namespace livgm::drivers::camera {
namespace {

using namespace std::chrono_literals;

// The fake camera as its own process, killed at the end of the test.
class FakeCamera {
  public:
    explicit FakeCamera(std::vector<std::string> extra = {}) : extra_(std::move(extra)) { start(); }
    ~FakeCamera() { kill(); }

    void start() {
        std::vector<std::string> args = {"arv-fake-gv-camera-0.8", "-i", "127.0.0.1", "-s", "LIVGMTEST"};
        args.insert(args.end(), extra_.begin(), extra_.end());
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ASSERT_EQ(posix_spawnp(&pid_, argv[0], nullptr, nullptr, argv.data(), environ), 0)
            << "arv-fake-gv-camera-0.8 (Debian aravis-tools) did not start: run scripts/bootstrap";
        // Up once it answers by address.
        const auto deadline = std::chrono::steady_clock::now() + 10s;
        while (std::chrono::steady_clock::now() < deadline) {
            GError* error = nullptr;
            if (ArvCamera* c = arv_camera_new("127.0.0.1", &error)) {
                g_object_unref(c);
                return;
            }
            g_clear_error(&error);
            std::this_thread::sleep_for(100ms);
        }
        FAIL() << "the fake camera never answered on 127.0.0.1";
    }
    void kill(int signal = SIGTERM) {
        if (pid_ <= 0) return;
        ::kill(pid_, signal);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }

  private:
    std::vector<std::string> extra_;
    pid_t pid_ = -1;
};

core::CameraDescription fakeCamera(const std::string& trigger, double rateHz) {
    core::CameraDescription d;
    d.name = "camera";
    d.driver = "aravis";
    d.width = 512, d.height = 512;
    d.rateHz = rateHz;
    d.encoding = "bayer_rggb8";
    d.intrinsics = {400, 400, 256, 256};
    d.distortion = {0, 0, 0, 0, 0};
    d.exposureUs = 5000;
    d.aravis.device = "127.0.0.1";
    d.aravis.trigger = trigger;
    d.aravis.discoveryTimeoutS = 2;
    return d;
}

struct Seen {
    std::vector<std::shared_ptr<const core::Image>> images;
    size_t cameraInfo = 0;
    std::vector<std::shared_ptr<const core::FrameInfo>> frameInfo;
    std::vector<std::shared_ptr<const core::CompressedImage>> jpeg;
    std::vector<std::shared_ptr<const core::CameraStatus>> status;
};

void drain(core::MessageQueue& queue, Seen& seen) {
    while (auto m = queue.pop(0ms)) {
        if (m->topic == "/camera/image_raw") seen.images.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload));
        if (m->topic == "/camera/camera_info") ++seen.cameraInfo;
        if (m->topic == "/camera/image/compressed") seen.jpeg.push_back(std::get<std::shared_ptr<const core::CompressedImage>>(m->payload));
        if (m->topic == "/camera/frame_info") seen.frameInfo.push_back(std::get<std::shared_ptr<const core::FrameInfo>>(m->payload));
        if (m->topic == "/camera/status") seen.status.push_back(std::get<std::shared_ptr<const core::CameraStatus>>(m->payload));
    }
}

// Runs the driver for `duration`, collecting what it publishes.
Seen runFor(AravisCamera& camera, core::Bus& bus, std::chrono::milliseconds duration) {
    auto queue = bus.subscribe("test", 10000);
    Seen seen;
    EXPECT_TRUE(camera.start().isOk());
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
        drain(*queue, seen);
        std::this_thread::sleep_for(10ms);
    }
    EXPECT_TRUE(camera.stop().isOk());
    drain(*queue, seen);
    return seen;
}

void expectGoodFrames(const Seen& seen, size_t atLeast) {
    ASSERT_GE(seen.images.size(), atLeast);
    EXPECT_EQ(seen.cameraInfo, seen.images.size());
    // Each frame's raw times beside it, for auditing the stamp.
    ASSERT_EQ(seen.frameInfo.size(), seen.images.size());
    for (size_t i = 0; i < seen.images.size(); ++i) {
        const auto& image = *seen.images[i];
        EXPECT_EQ(image.encoding, "bayer_rggb8");
        EXPECT_EQ(image.width, 512u);
        EXPECT_EQ(image.step, 512u);
        EXPECT_EQ(image.data.size(), 512u * 512u);
        if (i > 0) {
            EXPECT_GT(image.header.stamp, seen.images[i - 1]->header.stamp);
        }
        // The stamp is the camera's time moved onto rig time: never after the host had it.
        EXPECT_LE(image.header.stamp, image.header.receiveTime);
        const auto& raw = *seen.frameInfo[i];
        EXPECT_EQ(raw.header.stamp, image.header.stamp);
        EXPECT_EQ(raw.deviceTimeNs + raw.clockOffsetNs, image.header.stamp.nanoseconds());
        EXPECT_LE(raw.firstPacketTimeNs, image.header.receiveTime.nanoseconds());
    }
}

TEST(AravisCamera, StreamsBayerFramesFreeRunningAtTheRigRate) {
    FakeCamera fake;
    core::Bus bus;
    AravisCamera camera(fakeCamera("free", 20), std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(camera.configure(bus).isOk()) << camera.lastError();
    const Seen seen = runFor(camera, bus, 2000ms);
    expectGoodFrames(seen, 30);  // 40 at 20 Hz in 2 s
    EXPECT_LE(seen.images.size(), 45u);
    ASSERT_FALSE(seen.status.empty());
    EXPECT_TRUE(seen.status.front()->connected);
    EXPECT_NE(seen.status.front()->device.find("LIVGMTEST"), std::string::npos) << seen.status.front()->device;
    EXPECT_EQ(camera.status().malformed, 0u);
    // Aravis's fake has no timestamp latch: its clock is followed by the frames' arrival.
    EXPECT_EQ(camera.counters().at("clock_latches"), 0u);
}

TEST(AravisCamera, TheJpegPreviewComesAtItsOwnRateBesideTheRawFrames) {
    FakeCamera fake;
    core::Bus bus;
    auto d = fakeCamera("free", 20);
    d.aravis.previewQuality = 80;
    d.aravis.previewRateHz = 4;
    AravisCamera camera(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(camera.configure(bus).isOk()) << camera.lastError();
    const Seen seen = runFor(camera, bus, 2000ms);
    expectGoodFrames(seen, 30);
    // 4 Hz over 2 s: about 8, each a JPEG of the whole frame.
    EXPECT_GE(seen.jpeg.size(), 6u);
    EXPECT_LE(seen.jpeg.size(), 10u);
    for (const auto& j : seen.jpeg) {
        EXPECT_EQ(j->format, "jpeg");
        const cv::Mat decoded = cv::imdecode(j->data, cv::IMREAD_COLOR);
        EXPECT_EQ(decoded.cols, 512);
        EXPECT_EQ(decoded.rows, 512);
    }
}

TEST(AravisCamera, ASoftwareTriggerExposesOneFramePerTrigger) {
    FakeCamera fake;
    core::Bus bus;
    AravisCamera camera(fakeCamera("software", 10), std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(camera.configure(bus).isOk()) << camera.lastError();
    const Seen seen = runFor(camera, bus, 2000ms);
    expectGoodFrames(seen, 15);  // 20 triggers in 2 s
    EXPECT_LE(seen.images.size(), 21u);
}

TEST(AravisCamera, AValueTheCameraRefusesNamesTheFeatureAndTheRange) {
    FakeCamera fake;
    core::Bus bus;
    auto d = fakeCamera("free", 20);
    d.exposureUs = 5;  // the fake allows 10 us to 10 s
    AravisCamera camera(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    const auto status = camera.configure(bus);
    ASSERT_FALSE(status.isOk());
    EXPECT_NE(status.message().find("ExposureTime"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("10 to 10000000"), std::string::npos) << status.message();

    d = fakeCamera("free", 20);
    d.width = 4096;  // the fake's sensor is 2048 wide
    AravisCamera wide(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    const auto tooWide = wide.configure(bus);
    ASSERT_FALSE(tooWide.isOk());
    EXPECT_NE(tooWide.message().find("Width"), std::string::npos) << tooWide.message();
    EXPECT_NE(tooWide.message().find("2048"), std::string::npos) << tooWide.message();
}

TEST(AravisCamera, AnAbsentCameraIsAClearErrorOnlyWhenRequired) {
    core::Bus bus;
    auto d = fakeCamera("free", 20);
    d.aravis.device = "127.0.0.93";  // nobody there
    d.aravis.discoveryTimeoutS = 0.5;
    d.aravis.required = true;
    AravisCamera required(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    const auto status = required.configure(bus);
    ASSERT_FALSE(status.isOk());
    EXPECT_NE(status.message().find("no camera '127.0.0.93' answered"), std::string::npos) << status.message();

    d.aravis.required = false;
    AravisCamera optional(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    EXPECT_TRUE(optional.configure(bus).isOk());
    EXPECT_NE(optional.lastError().find("127.0.0.93"), std::string::npos);
}

// Aravis's fake drops GVSP packets at random (-r, per mille); frames that miss some are counted
// and never published. (Aravis 0.8.26 sends this fake no resend request: its n_resend_requests
// stays 0, so the resent count cannot be exercised here.)
TEST(AravisCamera, AFrameWithLostPacketsIsCountedAndNeverPublished) {
    FakeCamera fake({"-r", "2"});
    core::Bus bus;
    AravisCamera camera(fakeCamera("free", 20), std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(camera.configure(bus).isOk()) << camera.lastError();
    const Seen seen = runFor(camera, bus, 3000ms);
    expectGoodFrames(seen, 15);
    const auto s = camera.status();
    const uint64_t failed = core::failedBuffers(s);
    std::printf("lost ratio 0.2 %%: %zu frames published, %llu failed, %llu packets missing, %llu asked "
                "for again, %llu resent\n",
                seen.images.size(), static_cast<unsigned long long>(failed),
                static_cast<unsigned long long>(s.missingPackets),
                static_cast<unsigned long long>(s.resendRequests), static_cast<unsigned long long>(s.resentPackets));
    EXPECT_GT(s.missingPackets, 0u);
    // The driver asks for what it missed. Aravis 0.8's fake camera does not serve resend
    // requests (its GVCP handler has no PACKET_RESEND case), so nothing comes back from it.
    EXPECT_GT(s.resendRequests, 0u);
    EXPECT_GT(failed, 0u);
    // Every buffer the stream finished is either published or counted (but for those still in
    // the pool's queue when the stream stopped).
    const uint64_t handled = s.frames + failed + s.malformed, finished = s.completed + s.failures;
    EXPECT_LE(handled, finished);
    EXPECT_GE(handled + 8, finished) << "completed " << s.completed << " failures " << s.failures;
}

TEST(AravisCamera, ACameraThatGoesAwayIsLostThenFoundAgain) {
    auto fake = std::make_unique<FakeCamera>();
    core::Bus bus;
    auto d = fakeCamera("free", 20);
    AravisCamera camera(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(camera.configure(bus).isOk()) << camera.lastError();
    auto queue = bus.subscribe("test", 10000);
    Seen seen;
    ASSERT_TRUE(camera.start().isOk());
    const auto waitFor = [&](auto condition, std::chrono::milliseconds limit) {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end && !condition()) {
            drain(*queue, seen);
            std::this_thread::sleep_for(20ms);
        }
        drain(*queue, seen);
        return condition();
    };
    EXPECT_TRUE(waitFor([&] { return seen.images.size() >= 10; }, 3000ms));
    fake->kill(SIGKILL);
    const auto killed = std::chrono::steady_clock::now();
    EXPECT_TRUE(waitFor([&] { return !camera.status().connected; }, 4000ms));
    const double lostAfter = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
    std::printf("lost %.2f s after the kill\n", lostAfter);
    EXPECT_LT(lostAfter, 2.5);
    const size_t before = seen.images.size();
    fake = std::make_unique<FakeCamera>();
    EXPECT_TRUE(waitFor([&] { return seen.images.size() >= before + 10; }, 8000ms));
    ASSERT_TRUE(camera.stop().isOk());
    const auto s = camera.status();
    EXPECT_EQ(s.reconnects, 1u);
    const bool sawLost = std::any_of(seen.status.begin(), seen.status.end(), [](const auto& st) { return !st->connected; });
    EXPECT_TRUE(sawLost) << "the status topic never said the camera was lost";
}

}  // namespace
}  // namespace livgm::drivers::camera
