// The LIO on a deliberately corrupted stream of a synthetic session: empty scans, NaN points,
// a 0.3 s IMU gap, an IMU sample and a scan that go back in time. Each is skipped and counted,
// and the trajectory neither jumps nor loses its accuracy.
// Usage: lio_robustness_test SESSION_FILE (holding the session folder, see lio_sessions.sh)
#include <gtest/gtest.h>

#include <fstream>

#include "livgm/mapping/eval/trajectory_error.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"
#include "livgm/mapping/log/session_reader.hpp"

namespace livgm::mapping {
namespace {

std::string gSession;

std::vector<core::Message> readMessages() {
    std::vector<core::Message> messages;
    auto report = readSession(gSession, {"/livox/lidar", "/livox/imu"},
                              [&](const core::Message& m) { messages.push_back(m); });
    EXPECT_TRUE(report.isOk()) << report.status().message();
    return messages;
}

double largestStep(const Trajectory& t) {
    double largest = 0;
    for (size_t i = 1; i < t.size(); ++i) {
        largest = std::max(largest, (t[i].pose.translation() - t[i - 1].pose.translation()).norm());
    }
    return largest;
}

TEST(LioRobustness, ACorruptedSessionIsSkippedAndCountedNeverACrashOrAJump) {
    const auto messages = readMessages();
    ASSERT_GT(messages.size(), 10000u);
    const int64_t t0 = messages.front().header().stamp.nanoseconds();
    const auto at = [&](double s) { return t0 + static_cast<int64_t>(s * 1e9); };

    LidarInertialOdometry lio({});
    uint64_t emptied = 0, nans = 0, scans = 0;
    bool imuBackSent = false, scanBackSent = false;
    std::optional<core::PointCloud> earlierScan;
    for (const auto& m : messages) {
        const int64_t t = m.header().stamp.nanoseconds();
        if (const auto* imu = std::get_if<std::shared_ptr<const core::Imu>>(&m.payload)) {
            if (t > at(20.0) && t < at(20.3)) continue;  // a 0.3 s hole in the IMU stream
            lio.addImu(**imu);
            if (!imuBackSent && t > at(30)) {
                core::Imu back = **imu;
                back.header.stamp = back.header.stamp - std::chrono::milliseconds(10);
                lio.addImu(back);
                imuBackSent = true;
            }
            continue;
        }
        const auto& cloud = *std::get<std::shared_ptr<const core::PointCloud>>(m.payload);
        core::PointCloud scan = cloud;
        ++scans;
        if (scans % 40 == 0) {
            scan.points.clear();
            ++emptied;
        } else if (scans % 10 == 0) {
            for (size_t i = 0; i < scan.points.size(); i += 100) {
                scan.points[i].x = std::numeric_limits<float>::quiet_NaN();
                ++nans;
            }
        }
        if (t > at(39) && !earlierScan) earlierScan = cloud;
        lio.addScan(scan);
        if (t > at(40) && earlierScan && !scanBackSent) {
            lio.addScan(*earlierScan);  // a scan from a second ago, sent again
            scanBackSent = true;
        }
    }
    const auto& w = lio.warnings();
    EXPECT_EQ(w.emptyScans, emptied);
    EXPECT_EQ(w.nanPoints, nans);
    EXPECT_GE(w.imuGaps, 1u);
    EXPECT_EQ(w.imuBackwards, 1u);
    EXPECT_EQ(w.scanBackwards, 1u);

    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    const auto errors = compareTrajectories(gt.value(), lio.trajectory());
    ASSERT_TRUE(errors.isOk()) << errors.status().message();
    std::printf("corrupted stream: ATE %.4f m over %zu poses, largest step %.3f m\n",
                errors->ateRmseM, errors->matched, largestStep(lio.trajectory()));
    EXPECT_LT(errors->ateRmseM, 0.10);
    // Walking pace is about 1 m/s and scans come at 10 Hz: a step of more than 0.4 m between
    // poses (even across a skipped scan or the IMU hole) would be a jump.
    EXPECT_LT(largestStep(lio.trajectory()), 0.4);
}

LidarInertialOdometry runFrom(const std::vector<core::Message>& messages, double fromSeconds,
                              double noScansFor);

// The LIO on the session's stream from `fromSeconds` on.
LidarInertialOdometry runFrom(const std::vector<core::Message>& messages, double fromSeconds) {
    return runFrom(messages, fromSeconds, 0);
}

// Issue 6, point 2: no long static start. The walk stands still for its first second and then
// sets off; starting the stream later leaves the LIO 0.5, 0.3, 0.1 s or nothing of that second.
TEST(LioStart, AStillMomentOfATenthOfASecondOrTheWalkOffItselfIsEnough) {
    const auto messages = readMessages();
    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    for (const double from : {0.5, 0.7, 0.9, 1.0}) {
        const auto lio = runFrom(messages, from);
        const auto errors = compareTrajectories(gt.value(), lio.trajectory());
        ASSERT_TRUE(errors.isOk()) << errors.status().message();
        std::printf("%.1f s still: ATE %.4f m over %zu poses\n", 1 - from, errors->ateRmseM,
                    errors->matched);
        EXPECT_FALSE(lio.warnings().movingStart) << "from " << from << " s";
        EXPECT_GT(errors->matched, 550u) << "from " << from << " s";
        EXPECT_LT(errors->ateRmseM, 0.05) << "from " << from << " s";
        EXPECT_LT(largestStep(lio.trajectory()), 0.4) << "from " << from << " s";
    }
}

// The LIO on the session's stream from `fromSeconds` on, without the scans of the `noScansFor`
// seconds after that.
LidarInertialOdometry runFrom(const std::vector<core::Message>& messages, double fromSeconds,
                              double noScansFor) {
    const int64_t start =
        messages.front().header().stamp.nanoseconds() + static_cast<int64_t>(fromSeconds * 1e9);
    const int64_t scansFrom = start + static_cast<int64_t>(noScansFor * 1e9);
    LidarInertialOdometry lio({});
    for (const auto& m : messages) {
        const int64_t t = m.header().stamp.nanoseconds();
        if (t < start || (m.topic == "/livox/lidar" && t < scansFrom)) continue;
        lio.consume(m);
    }
    return lio;
}

// A start joined at `from` seconds ends on the truth: ATE under 5 cm and no jump. Prints `how`
// it started beside its first pose and ATE.
void expectOnTheTruth(const Trajectory& gt, const LidarInertialOdometry& lio, double from,
                      const std::string& how) {
    const auto errors = compareTrajectories(gt, lio.trajectory());
    ASSERT_TRUE(errors.isOk()) << errors.status().message();
    std::printf("from %.2f s: %s, first pose %.2f s, ATE %.4f m\n", from, how.c_str(),
                (lio.trajectory().front().stampNs - gt.front().stampNs) * 1e-9, errors->ateRmseM);
    EXPECT_LT(errors->ateRmseM, 0.05) << "from " << from << " s";
    EXPECT_LT(largestStep(lio.trajectory()), 0.4) << "from " << from << " s";
}

// Issue 11, point 2. Started mid-stride the rig is never still: after the 2 s wait the first
// scans, registered to each other, give the velocity and gravity. The start is close (its
// first 3 s: 0.4 cm) and the rest follows (1.2 cm); the 30-start test of the issue is
// lio_moving_start.sh.
TEST(LioStart, ARigThatIsNeverStillStartsFromItsFirstScans) {
    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    const auto lio = runFrom(readMessages(), 5.0);
    EXPECT_TRUE(lio.warnings().movingStart);
    EXPECT_TRUE(lio.warnings().startedFromScans) << lio.warnings().bootstrapFailure;
    ASSERT_GT(lio.trajectory().size(), 500u);
    // The poses of the start are kept: the trajectory begins with the first scan after 5 s.
    const double firstPose =
        (lio.trajectory().front().stampNs - gt->front().stampNs) * 1e-9;
    EXPECT_LT(firstPose, 5.25);
    const Trajectory start(lio.trajectory().begin(), lio.trajectory().begin() + 30);
    const auto startErrors = compareTrajectories(gt.value(), start);
    ASSERT_TRUE(startErrors.isOk()) << startErrors.status().message();
    const auto errors = compareTrajectories(gt.value(), lio.trajectory());
    ASSERT_TRUE(errors.isOk()) << errors.status().message();
    std::printf("from 5 s: first 3 s ATE %.4f m, whole run ATE %.4f m\n", startErrors->ateRmseM,
                errors->ateRmseM);
    EXPECT_LT(startErrors->ateRmseM, 0.06);
    EXPECT_LT(errors->ateRmseM, 0.10);
    EXPECT_LT(largestStep(lio.trajectory()), 0.4);
}

// Joined at 27.4 s, the wait's last second faces the bare west wall from 1-2 m: those scans
// leave the position along the wall open, and a start that solved its motion from them began
// 70 cm off (ATE 13 cm). Joined at 44.2 s, the wait gives a second of good scans and then the
// same wall; a start from that second alone met the wall unsettled (12.6 cm). Either way the
// start now waits, its window moving on, until every scan of it fixes every direction.
TEST(LioStart, AStartWaitsUntilItsScansFixEveryDirection) {
    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    const auto messages = readMessages();
    for (const double from : {27.37, 44.19}) {
        const auto lio = runFrom(messages, from);
        EXPECT_TRUE(lio.warnings().startedFromScans) << lio.warnings().bootstrapFailure;
        EXPECT_GT(lio.warnings().startRetries, 0u) << "from " << from << " s";
        EXPECT_NE(lio.warnings().bootstrapFailure.find("leaves a direction open"),
                  std::string::npos)
            << lio.warnings().bootstrapFailure;
        expectOnTheTruth(gt.value(), lio, from, std::to_string(lio.warnings().startRetries) + " retries");
    }
}

// Joined at 8.5 or 25.5 s, the wait's scans are good and the start is close, but about a second
// after the filter takes over it meets the bare west wall from 1-2 m (position conditioning
// 0.001-0.002), before its velocity, gravity and biases have settled: from there the IMU alone
// carried it 66 and 53 cm off. Such a start is now dropped and made again after the wall.
TEST(LioStart, AStartThatMeetsABlankWallBeforeItSettledIsMadeAgainAfterIt) {
    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    const auto messages = readMessages();
    for (const double from : {8.5, 25.5}) {
        const auto lio = runFrom(messages, from);
        const auto& w = lio.warnings();
        EXPECT_TRUE(w.startedFromScans) << w.bootstrapFailure;
        EXPECT_EQ(w.abandonedStarts, 1u) << "from " << from << " s";
        EXPECT_NE(w.abandonedWhy.find("fixes almost no direction"), std::string::npos) << w.abandonedWhy;
        const double firstPose = (lio.trajectory().front().stampNs - gt->front().stampNs) * 1e-9;
        // The wall is behind the new start: its window begins after it.
        EXPECT_GT(firstPose, from + 3) << "from " << from << " s";
        EXPECT_LT(firstPose, from + 6) << "from " << from << " s";
        EXPECT_EQ(lio.scanStats().front().stampNs, lio.trajectory().front().stampNs);
        expectOnTheTruth(gt.value(), lio, from,
                         std::to_string(w.abandonedStarts) + " abandoned (" + w.abandonedWhy + ")");
    }
}

// Without scans in the wait there is nothing to register: the start moves on with the stream
// and starts from the first scans that come (here 2.5 s after the IMU), saying how long it
// waited and why.
TEST(LioStart, AMovingStartWithoutScansWaitsForThemAndSaysWhy) {
    const auto gt = readTumTrajectory(gSession + "/gt/trajectory.tum");
    ASSERT_TRUE(gt.isOk());
    const auto lio = runFrom(readMessages(), 5.0, 2.5);
    EXPECT_TRUE(lio.warnings().movingStart);
    EXPECT_TRUE(lio.warnings().startedFromScans) << lio.warnings().bootstrapFailure;
    EXPECT_GT(lio.warnings().startRetries, 0u);
    EXPECT_NE(lio.warnings().bootstrapFailure.find("scans to start from"), std::string::npos)
        << lio.warnings().bootstrapFailure;
    const auto errors = compareTrajectories(gt.value(), lio.trajectory());
    ASSERT_TRUE(errors.isOk()) << errors.status().message();
    EXPECT_GT(errors->matched, 400u);
    EXPECT_LT(errors->ateRmseM, 0.05);
}

// Scans missing for longer than the LIO waits for a start from them (10 s): the IMU alone starts
// it, and the warnings say why.
TEST(LioStart, AMovingStartWithoutScansForTooLongFallsBackToTheImu) {
    const auto lio = runFrom(readMessages(), 5.0, 11.0);
    EXPECT_TRUE(lio.warnings().movingStart);
    EXPECT_FALSE(lio.warnings().startedFromScans);
    EXPECT_NE(lio.warnings().bootstrapFailure.find("scans to start from"), std::string::npos)
        << lio.warnings().bootstrapFailure;
    EXPECT_GT(lio.trajectory().size(), 400u);
}

}  // namespace
}  // namespace livgm::mapping

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    if (argc < 2) {
        std::fprintf(stderr, "usage: lio_robustness_test SESSION_FILE\n");
        return 2;
    }
    std::ifstream(argv[1]) >> livgm::mapping::gSession;
    return RUN_ALL_TESTS();
}
