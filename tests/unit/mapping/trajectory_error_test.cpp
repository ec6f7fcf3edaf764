#include "livgm/mapping/eval/trajectory_error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace livgm::mapping {
namespace {

// A walk around a 5 m circle at 1 m/s, facing along the path, 10 Hz, 60 s.
Trajectory circleWalk() {
    Trajectory t;
    for (int i = 0; i <= 600; ++i) {
        const double s = i * 0.1, a = s / 5.0;
        StampedPose p;
        p.stampNs = 1'000'000'000 + int64_t{i} * 100'000'000;
        p.pose.translation() =
            Eigen::Vector3d(5 * std::cos(a), 5 * std::sin(a), 1.2 + 0.05 * std::sin(3 * a));
        p.pose.linear() =
            Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        t.push_back(p);
    }
    return t;
}

Eigen::Isometry3d someRigidMotion() {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
    m.translation() = Eigen::Vector3d(3, -2, 0.5);
    return m;
}

}  // namespace

TEST(TrajectoryError, AnEstimateInAnotherFrameHasNoATEButAnErrorFromTheInitialPoseOnlyIfItDrifts) {
    const Trajectory gt = circleWalk();
    Trajectory est = gt;
    std::mt19937 random(3);
    std::normal_distribution<double> noise(0, 0.01);
    for (auto& p : est) {
        p.pose = someRigidMotion() * p.pose;
        p.pose.translation() += Eigen::Vector3d(noise(random), noise(random), noise(random));
    }
    const auto e = compareTrajectories(gt, est);
    ASSERT_TRUE(e.isOk()) << e.status().message();
    EXPECT_EQ(e->matched, gt.size());
    EXPECT_NEAR(e->pathLengthM, 60, 0.2);
    EXPECT_NEAR(e->ateRmseM, 0.01 * std::sqrt(3.0), 0.004);  // the noise, nothing else
    EXPECT_LT(e->unalignedRmseM, 0.05);                      // the first pose pins the frame
    EXPECT_NEAR(e->rpe1m.translationRmseM, 0.01 * std::sqrt(6.0), 0.006);
    EXPECT_GT(e->rpe10m.pairs, 400u);
}

TEST(TrajectoryError, DriftShowsInTheUnalignedErrorAndTheRelativeError) {
    const Trajectory gt = circleWalk();
    Trajectory est = gt;
    // A heading that creeps by 0.1 deg per metre walked: the classic LIO yaw drift.
    for (size_t i = 0; i < est.size(); ++i) {
        const double walked = i * 0.1;
        const Eigen::AngleAxisd yaw(walked * 0.1 * M_PI / 180, Eigen::Vector3d::UnitZ());
        est[i].pose = Eigen::Isometry3d(yaw) * gt[i].pose;
    }
    const auto e = compareTrajectories(gt, est);
    ASSERT_TRUE(e.isOk());
    EXPECT_GT(e->unalignedMaxM, 0.4);
    EXPECT_LT(e->ateRmseM, e->unalignedRmseM);
    EXPECT_NEAR(e->rpe10m.rotationRmseDeg, 1.0, 0.1);
    EXPECT_NEAR(e->rpe1m.rotationRmseDeg, 0.1, 0.02);
}

TEST(TrajectoryError, GroundTruthIsInterpolatedAtTheEstimatesTimes) {
    Trajectory gt = circleWalk();
    Trajectory est;
    for (size_t i = 0; i + 1 < gt.size(); i += 7) {
        StampedPose p;
        p.stampNs = (gt[i].stampNs + gt[i + 1].stampNs) / 2;
        p.pose.translation() = (gt[i].pose.translation() + gt[i + 1].pose.translation()) / 2;
        p.pose.linear() = gt[i].pose.linear();
        est.push_back(p);
    }
    const auto e = compareTrajectories(gt, est);
    ASSERT_TRUE(e.isOk());
    EXPECT_LT(e->ateRmseM, 1e-3);
}

TEST(TrajectoryError, TrajectoriesOfDifferentSessionsAreRefused) {
    Trajectory gt = circleWalk();
    Trajectory est = gt;
    for (auto& p : est) p.stampNs += 3600'000'000'000;
    const auto e = compareTrajectories(gt, est);
    ASSERT_FALSE(e.isOk());
    EXPECT_NE(e.status().message().find("same session"), std::string::npos);
}

TEST(TumTrajectory, RoundTripsAndNamesTheLineOfABadPose) {
    const auto dir = std::filesystem::temp_directory_path() / "livgm_tests" / "tum";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "t.tum").string();
    const Trajectory written = circleWalk();
    ASSERT_TRUE(writeTumTrajectory(path, written).isOk());
    const auto read = readTumTrajectory(path);
    ASSERT_TRUE(read.isOk());
    ASSERT_EQ(read->size(), written.size());
    EXPECT_EQ(read->back().stampNs, written.back().stampNs);
    EXPECT_TRUE(read->back().pose.isApprox(written.back().pose, 1e-6));

    std::ofstream(dir / "bad.tum") << "# header\n1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n";
    const auto bad = readTumTrajectory((dir / "bad.tum").string());
    ASSERT_FALSE(bad.isOk());
    EXPECT_NE(bad.status().message().find("bad.tum:3:"), std::string::npos)
        << bad.status().message();

    // Found by tum_fuzz: a time past 64-bit nanoseconds became INT64_MIN, and the differences
    // between stamps then overflowed. It is an error that names the line.
    std::ofstream(dir / "huge.tum") << "1.0 0 0 0 0 0 0 1\n7e76 0 0 0 0 0 0 1\n";
    const auto huge = readTumTrajectory((dir / "huge.tum").string());
    ASSERT_FALSE(huge.isOk());
    EXPECT_NE(huge.status().message().find("huge.tum:2: time"), std::string::npos) << huge.status().message();
    EXPECT_NE(huge.status().message().find("out of range"), std::string::npos);
}

}  // namespace livgm::mapping
