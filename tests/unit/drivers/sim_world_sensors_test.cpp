// The simulated sensors against the synthetic world they measure: LiDAR points on the true
// surfaces, camera pixels on the texture the ground truth was sampled from, and an IMU whose
// integration drifts only as much as its noise says it should.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../../../drivers/sim/sim_camera.hpp"
#include "../../../drivers/sim/sim_imu.hpp"
#include "../../../drivers/sim/sim_lidar.hpp"
#include "livgm/sim/world.hpp"

namespace livgm::drivers::sim {
namespace {

std::shared_ptr<const World> walkIn(const std::string& scene, uint64_t seed = 3) {
    core::WorldDescription d;
    d.scene = scene;
    d.trajectory = "handheld_walk";
    d.seed = seed;
    auto w = World::fromDescription(d, core::Stamp::fromSeconds(1'767'225'600));
    EXPECT_TRUE(w.isOk()) << w.status().message();
    return w.value();
}

template <typename Payload>
std::vector<std::shared_ptr<const Payload>> produce(PeriodicDevice& device, core::Stamp first,
                                                    int count) {
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    EXPECT_TRUE(device.configure(bus).isOk());
    for (int i = 0; i < count; ++i)
        EXPECT_TRUE(device.produceAt(first + device.period() * i).isOk());
    std::vector<std::shared_ptr<const Payload>> out;
    while (auto m = queue->pop(std::chrono::milliseconds(0))) {
        if (auto* p = std::get_if<std::shared_ptr<const Payload>>(&m->payload)) out.push_back(*p);
    }
    return out;
}

// A small pinhole camera without distortion, looking along the body's x axis.
core::CameraDescription smallCamera(uint32_t width, uint32_t height, double focal,
                                    const std::string& encoding) {
    core::CameraDescription d;
    d.name = "camera";
    d.width = width, d.height = height;
    d.intrinsics = {focal, focal, width / 2.0, height / 2.0};
    d.distortion = {0, 0, 0, 0, 0};
    d.encoding = encoding;
    return d;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& w) {
    const double angle = w.norm();
    if (angle < 1e-12) return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

class LidarIn : public ::testing::TestWithParam<std::string> {};

TEST_P(LidarIn, PointsLieOnTheTrueSurfacesWithinTheRangeNoise) {
    const auto world = walkIn(GetParam());
    core::LidarDescription d;
    d.name = "avia";
    d.rangeNoiseM = 0.02;
    SimLidar lidar(d, world);
    const auto scans =
        produce<core::PointCloud>(lidar, world->origin() + std::chrono::seconds(6), 2);
    ASSERT_EQ(scans.size(), 2u);
    std::vector<double> errors;
    for (const auto& scan : scans) {
        ASSERT_GT(scan->points.size(),
                  GetParam() == "courtyard" ? 10000u : 23000u);  // the sky returns nothing
        for (size_t i = 0; i < scan->points.size(); i += 7) {
            const auto& p = scan->points[i];
            const Eigen::Vector3d v(p.x, p.y, p.z);
            const auto pose = world->poseAt(scan->header.stamp + core::Duration(p.offsetNs));
            // The beam's true surface (through glass, or mirrored by it where that echo is the
            // stronger).
            const auto truth =
                world->lidarReturn(pose.position, pose.orientation * v.normalized(), 200);
            ASSERT_TRUE(truth);
            errors.push_back(std::abs(v.norm() - truth->range));
        }
    }
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    // The median of |N(0, σ)| is 0.67σ; at most σ.
    EXPECT_LE(errors[errors.size() / 2], d.rangeNoiseM);
    EXPECT_GT(errors[errors.size() / 2], 0.4 * d.rangeNoiseM);  // and the noise is really there
}

INSTANTIATE_TEST_SUITE_P(Scenes, LidarIn, ::testing::Values("room", "corridor", "courtyard"));

TEST(SpinningLidar, TurnsOncePerScanWithColumnsOf128Beams) {
    const auto world = walkIn("courtyard");
    core::LidarDescription d;
    d.name = "os1";
    d.model = "os1_128";
    d.pointsPerSecond = 128.0 * 1024 * 10;
    d.maxRangeM = 120;
    d.rangeNoiseM = 0.015;
    SimLidar lidar(d, world);
    const auto scans =
        produce<core::PointCloud>(lidar, world->origin() + std::chrono::seconds(6), 1);
    ASSERT_EQ(scans.size(), 1u);
    const auto& points = scans[0]->points;
    // Half the beams look at the open sky of the courtyard; the other half all return.
    EXPECT_GT(points.size(), 128u * 1024 / 3);
    EXPECT_LT(points.size(), 128u * 1024);
    std::set<int> beams;
    double minAzimuth = 10, maxAzimuth = -10;
    for (const auto& p : points) {
        beams.insert(p.line);
        const double azimuth = std::atan2(p.y, p.x);
        minAzimuth = std::min(minAzimuth, azimuth), maxAzimuth = std::max(maxAzimuth, azimuth);
        const double elevation = std::atan2(p.z, std::hypot(p.x, p.y)) * 180 / M_PI;
        EXPECT_LE(std::abs(elevation), 22.6);
    }
    EXPECT_GE(beams.size(), 60u);
    EXPECT_LT(minAzimuth, -3.0);  // all the way round
    EXPECT_GT(maxAzimuth, 3.0);
    // The beams of one column share their time; columns are 100 ms / 1024 apart.
    EXPECT_EQ(points.front().offsetNs, 0u);
    EXPECT_NEAR(points.back().offsetNs, 100e6 * 1023 / 1024, 1e5);
}

TEST(SensorClocks, ADeviceClockOffsetDelaysWhatItStamps) {
    const auto world = walkIn("room");
    core::ImuDescription d;
    d.name = "imu";
    SimImu onTime(d, world);
    d.timeOffset = std::chrono::milliseconds(20);
    SimImu late(d, world);
    const core::Stamp t = world->origin() + std::chrono::seconds(5);
    const auto a = produce<core::Imu>(onTime, t - std::chrono::milliseconds(20), 1);
    const auto b = produce<core::Imu>(late, t, 1);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0]->header.stamp, t);
    EXPECT_NEAR(a[0]->linearAcceleration.x, b[0]->linearAcceleration.x, 1e-9);
    EXPECT_NEAR(a[0]->angularVelocity.z, b[0]->angularVelocity.z, 1e-9);
}

TEST(SimCameraInTheWorld, ARollingShutterReadsEachRowAtItsOwnTime) {
    const auto world = walkIn("room");
    auto d = smallCamera(160, 128, 100, "mono8");
    SimCamera global(d, world);
    d.shutter = "rolling";
    d.lineTimeUs = 200;  // 26 ms top to bottom: a visible skew while walking
    SimCamera rolling(d, world);
    const core::Stamp t = world->origin() + std::chrono::seconds(7);
    const auto g = produce<core::Image>(global, t, 1)[0];
    const auto r = produce<core::Image>(rolling, t, 1)[0];
    const auto rowDiff = [&](uint32_t row) {
        int diff = 0;
        for (uint32_t u = 0; u < d.width; ++u)
            diff += std::abs(g->data[row * d.width + u] - r->data[row * d.width + u]);
        return diff;
    };
    EXPECT_EQ(rowDiff(64), 0);   // the middle row is read at the stamp
    EXPECT_GT(rowDiff(2), 500);  // the first and last rows are read 13 ms away from it
    EXPECT_GT(rowDiff(125), 500);
}

// The renderer tests each tile of pixels against the shapes its cone of rays can reach (and
// renders ahead, in bands, on every core); none of that may change a pixel. With an instant
// exposure every pixel is one ray, which the test casts itself against the whole scene.
class SimCameraPixels : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(SimCameraPixels, AreTheRaysCastAgainstEveryShape) {
    const auto& [scene, shutter] = GetParam();
    const auto world = walkIn(scene);
    auto d = smallCamera(200, 150, 110, "rgb8");  // a wide view: about 85 x 69 degrees
    d.exposureUs = 0;
    d.shutter = shutter;
    // 30 ms a row, 4.5 s top to bottom: far slower than any sensor, so that a band of 16 rows
    // is taken from poses up to half a metre and tens of degrees apart. The tiles' cones must
    // widen by that spread: without it every scene here loses pixels (4 ms a row did not show it).
    d.lineTimeUs = shutter == "rolling" ? 30000 : 0;
    SimCamera camera(d, world);
    for (const int seconds : {4, 9, 15}) {
        const core::Stamp t = world->origin() + std::chrono::seconds(seconds);
        const auto image = produce<core::Image>(camera, t, 2)[0];  // the second renders ahead
        int differing = 0;
        for (uint32_t v = 0; v < d.height; ++v) {
            // The row's pose as the camera takes it: read out (v - h/2) line times from t.
            const double rowNs = (static_cast<double>(v) - d.height / 2.0) * d.lineTimeUs * 1e3;
            const auto pose = world->poseAt(t + core::Duration(static_cast<int64_t>(rowNs)));
            for (uint32_t u = 0; u < d.width; ++u) {
                const Eigen::Vector3d ray = Eigen::Vector3d(1, -(u + 0.5 - d.width / 2.0) / 110,
                                                            -(v + 0.5 - d.height / 2.0) / 110)
                                                .normalized();
                const auto hit = world->raycast(pose.position, pose.orientation * ray, 1e3);
                const Eigen::Vector3d rgb = hit ? hit->rgb : Eigen::Vector3d(0.55, 0.7, 0.9);
                const uint8_t* got = &image->data[static_cast<size_t>(v) * image->step + 3 * u];
                for (int c = 0; c < 3; ++c) {
                    const auto expected =
                        static_cast<uint8_t>(std::clamp(rgb[c] * 255.0, 0.0, 255.0));
                    differing += got[c] != expected;
                }
            }
        }
        EXPECT_EQ(differing, 0) << scene << ", " << shutter << " shutter, at " << seconds << " s";
    }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SimCameraPixels,
    ::testing::Combine(::testing::Values("room", "corridor", "courtyard", "street"),
                       ::testing::Values("global", "rolling")),
    [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

TEST(SimCameraInTheWorld, ALongExposureBlursTheImageWhileWalking) {
    const auto world = walkIn("room");
    auto d = smallCamera(160, 128, 100, "mono8");
    d.exposureUs = 10;
    SimCamera sharp(d, world);
    d.exposureUs = 40000;
    SimCamera blurred(d, world);
    const core::Stamp t = world->origin() + std::chrono::seconds(7);
    const auto a = produce<core::Image>(sharp, t, 1)[0];
    const auto b = produce<core::Image>(blurred, t, 1)[0];
    int differing = 0;
    for (size_t i = 0; i < a->data.size(); ++i) differing += std::abs(a->data[i] - b->data[i]) > 10;
    // 40 ms of walking moves edges by several pixels; 10 µs moves nothing.
    EXPECT_GT(differing, static_cast<int>(a->data.size() / 20));
}

TEST(SimCameraInTheWorld, AnL515LikeDepthCameraMeasuresMillimetresUpToItsRange) {
    const auto world = walkIn("corridor");
    auto d = smallCamera(256, 192, 180, "16UC1");
    d.maxRangeM = 9;
    SimCamera camera(d, world);
    const core::Stamp t = world->origin() + std::chrono::seconds(6);
    const auto image = produce<core::Image>(camera, t, 1)[0];
    EXPECT_EQ(image->step, 512u);
    const auto pose = world->poseAt(t);
    int checked = 0, beyondRange = 0;
    for (uint32_t v = 0; v < d.height; v += 7) {
        for (uint32_t u = 0; u < d.width; u += 7) {
            const uint16_t mm = image->data[v * image->step + 2 * u] |
                                (image->data[v * image->step + 2 * u + 1] << 8);
            const Eigen::Vector3d ray =
                Eigen::Vector3d(1, -(u + 0.5 - 128) / 180, -(v + 0.5 - 96) / 180).normalized();
            const auto hit = world->raycast(pose.position, pose.orientation * ray, 1000);
            ASSERT_TRUE(hit);  // the corridor is closed
            const double z = hit->range * ray.x();
            if (z > 9) {
                EXPECT_EQ(mm, 0) << "beyond 9 m the L515 returns nothing";
                ++beyondRange;
            } else {
                EXPECT_NEAR(mm, z * 1000, 1.0);
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 200);
    EXPECT_GT(beyondRange, 10);  // down a 40 m corridor, the far end is out of range
}

TEST(SimCameraInTheWorld, GroundTruthPointsProjectOntoTheirTexture) {
    const auto world = walkIn("room");
    auto d = smallCamera(320, 256, 200, "rgb8");
    SimCamera camera(d, world);
    const core::Stamp t = world->origin() + std::chrono::seconds(8);
    const auto frames = produce<core::Image>(camera, t, 1);
    ASSERT_EQ(frames.size(), 1u);
    const auto& image = *frames[0];
    const auto pose = world->poseAt(t);
    const Eigen::Matrix3d worldFromCamera = pose.orientation;  // zero extrinsic
    int compared = 0, close = 0;
    for (const auto& shape : world->scene().shapes) {
        std::vector<::livgm::sim::SurfaceSample> samples;
        shape->sample(0.05, samples);
        const auto& material = world->scene().materials[shape->material()];
        for (const auto& s : samples) {
            const Eigen::Vector3d b = worldFromCamera.transpose() * (s.point - pose.position);
            if (b.x() < 0.3) continue;
            // Camera body (x forward, y left, z up) to pixels.
            const double u = 200 * (-b.y() / b.x()) + 160, v = 200 * (-b.z() / b.x()) + 128;
            if (u < 1 || v < 1 || u > 318 || v > 254) continue;
            const Eigen::Vector3d dir = (s.point - pose.position).normalized();
            const auto seen = world->raycast(pose.position, dir, 100);
            if (!seen || std::abs(seen->range - (s.point - pose.position).norm()) > 0.01)
                continue;  // hidden
            // The pixel whose centre is nearest: half a pixel away at most.
            const int px = static_cast<int>(u), py = static_cast<int>(v);
            const uint8_t* rgb = &image.data[static_cast<size_t>(py) * image.step + px * 3];
            const Eigen::Vector3d expected = ::livgm::sim::shade(material, s.u, s.v, s.normal, dir);
            const Eigen::Vector3d got(rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
            ++compared;
            close += (got - expected).cwiseAbs().maxCoeff() < 0.08;
        }
    }
    ASSERT_GT(compared, 2000);
    EXPECT_GT(close, compared * 9 / 10) << close << " of " << compared;
}

TEST(SimImuInTheWorld, IntegrationDriftsOnlyAsItsNoisePredicts) {
    const auto world = walkIn("room", 5);
    core::ImuDescription d;
    d.name = "imu";
    d.rateHz = 200;
    d.extrinsic.translation = {0.05, -0.03, 0.02};  // a lever arm: its terms are in the signal
    const core::Stamp start = world->origin() + std::chrono::seconds(4);
    const auto integrate = [&](double gyroNoise, double accelNoise) {
        d.gyroNoise = gyroNoise, d.accelNoise = accelNoise;
        SimImu imu(d, world);
        const auto samples = produce<core::Imu>(imu, start, 2001);  // 10 s
        // The IMU point's true initial state.
        const Eigen::Vector3d lever(d.extrinsic.translation[0], d.extrinsic.translation[1],
                                    d.extrinsic.translation[2]);
        const auto pointAt = [&](core::Stamp t) {
            const auto pose = world->poseAt(t);
            return Eigen::Vector3d(pose.position + pose.orientation * lever);
        };
        Eigen::Matrix3d R = world->poseAt(start).orientation;
        Eigen::Vector3d p = pointAt(start);
        const double h = 1e-3;
        Eigen::Vector3d v = (pointAt(start + std::chrono::microseconds(1000)) -
                             pointAt(start - std::chrono::microseconds(1000))) /
                            (2 * h);
        const double dt = 0.005;
        const Eigen::Vector3d g(0, 0, -9.80665);
        const auto vec = [](const core::Vector3& x) { return Eigen::Vector3d(x.x, x.y, x.z); };
        for (size_t k = 0; k + 1 < samples.size(); ++k) {
            const Eigen::Vector3d w0 = vec(samples[k]->angularVelocity),
                                  w1 = vec(samples[k + 1]->angularVelocity);
            const Eigen::Matrix3d Rnext = R * expSO3(0.5 * (w0 + w1) * dt);
            const Eigen::Vector3d a0 = R * vec(samples[k]->linearAcceleration) + g;
            const Eigen::Vector3d a1 = Rnext * vec(samples[k + 1]->linearAcceleration) + g;
            p += v * dt + (a0 / 3 + a1 / 6) * dt * dt;
            v += 0.5 * (a0 + a1) * dt;
            R = Rnext;
        }
        return (p - pointAt(start + std::chrono::seconds(10))).norm();
    };
    // Without noise the IMU is the trajectory's own derivative: centimetres at most after 10 s.
    EXPECT_LT(integrate(0, 0), 0.03);
    // With the BMI088-like noise of hw/rigs/sim.yaml: σ from accelerometer white noise
    // n_a·T^1.5/√3 and from gyro white noise g·n_g·T^2.5/√20, per axis.
    const double na = 0.0016, ng = 0.00016, T = 10;
    const double sigma = std::hypot(na * std::pow(T, 1.5) / std::sqrt(3.0),
                                    9.80665 * ng * std::pow(T, 2.5) / std::sqrt(20.0));
    EXPECT_LT(integrate(ng, na), 4 * std::sqrt(3.0) * sigma);
}


// A turn-on bias is an offset in the IMU's own frame, the same in every sample while the rig
// walks and turns (the walk adds nothing here: no bias walk), on top of the very motion the
// IMU without it measures; the white noise comes on top of both, sample for sample the same.
TEST(SimImuInTheWorld, ATurnOnBiasOffsetsEverySampleInTheImusFrame) {
    const auto world = walkIn("room", 5);
    core::ImuDescription d;
    d.name = "imu";
    d.rateHz = 200;
    d.gyroNoise = 0.00016, d.accelNoise = 0.0016;
    d.extrinsic.rotationRpyDeg = {0, 0, 90};  // the IMU's frame is not the body's
    const core::Stamp start = world->origin() + std::chrono::seconds(4);
    SimImu plainImu(d, world);
    d.turnOnBias.gyro = {0.01, -0.02, 0.005};
    d.turnOnBias.accel = {0.2, 0, -0.1};
    SimImu biasedImu(d, world);
    const auto plain = produce<core::Imu>(plainImu, start, 400);
    const auto biased = produce<core::Imu>(biasedImu, start, 400);
    ASSERT_EQ(plain.size(), biased.size());
    double worst = 0;
    for (size_t k = 0; k < plain.size(); ++k) {
        const auto& p = *plain[k];
        const auto& b = *biased[k];
        worst = std::max({worst, std::abs(b.angularVelocity.x - p.angularVelocity.x - 0.01),
                          std::abs(b.angularVelocity.y - p.angularVelocity.y + 0.02),
                          std::abs(b.angularVelocity.z - p.angularVelocity.z - 0.005),
                          std::abs(b.linearAcceleration.x - p.linearAcceleration.x - 0.2),
                          std::abs(b.linearAcceleration.y - p.linearAcceleration.y),
                          std::abs(b.linearAcceleration.z - p.linearAcceleration.z + 0.1)});
    }
    EXPECT_LT(worst, 1e-9);
}

}  // namespace livgm::drivers::sim
