// SPDX-License-Identifier: MIT
// LidarInertialOdometry: the LIO of the rig (paper §III-A). IMU samples drive the filter
// forward; each scan is undistorted by its per-point times, matched against the voxel map's
// planes in an iterated update, and then added to the map. It takes core messages one at a
// time, so a live bus and a log feed it the same way.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_set>
#include <variant>
#include <vector>

#include "livgm/core/messages.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"
#include "livgm/mapping/lio/ieskf.hpp"
#include "livgm/mapping/lio/motion_bootstrap.hpp"
#include "livgm/mapping/voxelmap/voxel_map.hpp"

namespace livgm::mapping {

struct LioConfig {
    VoxelMapConfig map;
    ImuNoise imu;
    double rangeSigmaM = 0.02;      // LiDAR range noise (standard deviation)
    double bearingSigmaDeg = 0.05;  // LiDAR bearing noise (standard deviation, degrees)
    double blindM = 0.3;            // points nearer than this are the rig itself
    double downsampleM = 0.2;       // one point per cell of this size enters the update
    // The registered points kept for the Gaussian map (map/points.ply): the first to land in
    // each cell of this size, in the world frame; 0 keeps none.
    double keptPointsCellM = 0.1;
    int maxIterations = 5;
    // The filter starts from a still moment of the IMU: its average gives gravity's direction
    // and the gyro bias. The window closes after initSeconds, or when the rig starts to move
    // after at least minStillSeconds; a rig that is not still within maxWaitForStillSeconds
    // starts moving: from its first scans registered to each other (motion_bootstrap.hpp),
    // or where those do not hold, from every IMU sample of that wait (both in the warnings).
    double initSeconds = 0.5;
    double minStillSeconds = 0.1;
    double maxWaitForStillSeconds = 2.0;
    // Where the scans of that wait give no start (motion_bootstrap.hpp: a blank wall ahead, too
    // few matched points), the wait moves on by movingStartRetrySeconds and tries again, up to
    // this long after the first IMU sample; then the IMU alone starts it.
    double maxWaitForMotionStartSeconds = 10.0;
    double movingStartRetrySeconds = 0.5;
    // Gravity's size, the local value (9.78 at the equator to 9.83 at the poles; the filter
    // refines it a little). Where the rig was never still, the mean specific force of a walk
    // is not it (a 2 s walk's came out 1 % high). Where it was, that mean is gravity plus the
    // accelerometer's offset: what it exceeds this by is the offset along the vertical.
    double gravityMS2 = 9.81;
    // After a start from motion the accelerometer noise is taken as this (m/s^2/sqrt(Hz)) for
    // this long: the start's velocity, gravity and accelerometer bias come from a short walk,
    // and the scans must be able to correct them (with the IMU's own 2e-3, 4 of the room walk's
    // 90 moving starts of bench/lio_moving_start.sh ended 12-54 cm off; with 1e-2, one).
    double movingStartAccelSigma = 1e-2;
    double movingStartSettleSeconds = 10;
    // A still start knows the accelerometer's offset along the vertical (gravityMS2) but not
    // across it, where it only tilts the start until the rig turns and sways. The map of the
    // first seconds is built while the filter learns it, and keeps what that got wrong: with
    // 20 mg across, a 30 s room walk mapped 3.4 cm off instead of 0.95. So the LIO keeps every
    // message from the first on, and once the filter has learnt the offset (it has run at
    // least secondStartAfterSeconds after a still start, and the offset across the vertical
    // moved less than secondStartSettledMg over the last secondStartSettledSeconds) it starts
    // again from the same moment with that offset, over the same messages; at the latest
    // secondStartLatestSeconds after the start, with what it has by then. The Avia's scans
    // are 5.8 MB a second, so the messages kept peak at 60-130 MB, then go. 0: one start only.
    double secondStartAfterSeconds = 8;
    double secondStartLatestSeconds = 20;
    double secondStartSettledMg = 1;
    double secondStartSettledSeconds = 3;
    // A start from motion whose filter meets a scan that fixes almost nothing (a blank wall
    // at arm's length: position conditioning under abandonStartBelow) within this long of
    // starting has not yet settled the velocity, gravity and biases that the IMU alone must
    // then carry it on, and in the room walk went 10-66 cm off from there. Such a start is
    // abandoned: map and trajectory are dropped and the start is made again from the scans
    // after it, at most maxAbandonedStarts times. (The corridor's degenerate scans, along its
    // axis only, stay above 0.005.)
    double abandonStartWithinSeconds = 2;
    double abandonStartBelow = 0.002;
    int maxAbandonedStarts = 3;
    double stillGyroRadS = 0.05;  // a sample this far from the window's mean ends the stillness
    double stillAccelMS2 = 0.15;
    double maxImuGapS = 0.05;       // a longer gap between IMU samples is reported
    double degenerateBelow = 0.02;  // position conditioning under this marks a scan degenerate
    int evictEvery = 20;            // scans between local-map evictions
    Eigen::Isometry3d imuFromLidar = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d bodyFromImu = Eigen::Isometry3d::Identity();
    std::string lidarTopic = "/livox/lidar";
    std::string imuTopic = "/livox/imu";
};

struct ScanStats {
    int64_t stampNs = 0;  // of the pose: the end of the scan
    double seconds = 0;   // processing time
    size_t pointsIn = 0;
    size_t pointsUsed = 0;  // matched to a plane in the last iteration
    int iterations = 0;
    double positionConditioning = 0;
    bool degenerate = false;
};

// What was skipped and why, with counts: never a silent drop.
struct LioWarnings {
    uint64_t emptyScans = 0;
    uint64_t nanPoints = 0;
    uint64_t imuGaps = 0;
    uint64_t imuBackwards = 0;     // an IMU stamp not after the previous one
    uint64_t scanBackwards = 0;    // a scan that starts before the previous one ended
    uint64_t scansWithoutImu = 0;  // scans before the IMU could initialise the filter (a rig
                                   // that started moving; a still start maps them)
    uint64_t unmatchedScans = 0;   // scans with no point matched (kept on the IMU alone)
    bool movingStart = false;      // never still at the start
    // A moving start whose velocity and gravity came from the first scans registered to each
    // other; false with movingStart, they were guesses from the IMU alone, and
    // bootstrapFailure says why the scans could not give them.
    bool startedFromScans = false;
    // The first try's reason and, where it differs, the last's ("...; then ..."): a later try
    // may have started it. A start that waited for scans and then for scans that fix every
    // direction says both.
    std::string bootstrapFailure;
    uint64_t startRetries = 0;     // times the start's window moved on (movingStartRetrySeconds)
    uint64_t abandonedStarts = 0;  // moving starts dropped for a blank scan soon after them
    std::string abandonedWhy;      // the last
};

// A still start made again with the accelerometer offset the first one learnt
// (LioConfig::secondStartAfterSeconds): not a fault, the LIO's normal way.
struct SecondStartReport {
    Eigen::Vector3d firstStartAccelBiasMg = Eigen::Vector3d::Zero();  // learnt, IMU frame
    double replayedSeconds = 0;  // of data made again from the still moment
    // What the replay took, in one go (the per-scan times count the second pass only).
    double milliseconds = 0;
};

class LidarInertialOdometry {
  public:
    explicit LidarInertialOdometry(LioConfig config);

    // Takes the message if it is the LiDAR or IMU topic; scans are processed as soon as the
    // IMU has reached their end.
    void consume(const core::Message& message);
    void addImu(const core::Imu& imu);
    void addScan(const core::PointCloud& scan);

    // Body poses at the end of each processed scan, with their statistics.
    const Trajectory& trajectory() const { return trajectory_; }
    const std::vector<ScanStats>& scanStats() const { return stats_; }
    const LioWarnings& warnings() const { return warnings_; }
    const VoxelMap& map() const { return map_; }
    // The registered, undistorted points kept (see LioConfig::keptPointsCellM), world frame.
    const std::vector<Eigen::Vector3f>& keptPoints() const { return keptPoints_; }
    bool initialised() const { return filter_.has_value(); }
    // The filter's state after the last scan (its biases: what the IMU's offsets came out as);
    // none before initialisation.
    const NavState* state() const { return filter_ ? &filter_->state() : nullptr; }
    const std::optional<SecondStartReport>& secondStart() const { return secondStart_; }
    const LioConfig& config() const { return config_; }

  private:
    Eigen::Vector3d meanSpecificForceAtLast(size_t first, size_t last) const;
    // The IMU pose at one instant of the scan, for undistortion.
    struct PoseAt {
        int64_t stampNs;
        Eigen::Matrix3d rotation;
        Eigen::Vector3d position, velocity, accelWorld, gyro;
    };
    void processReadyScans();
    // Starts the filter once the IMU samples allow it (see LioConfig::initSeconds).
    void initialise();
    void startFilter(size_t first, size_t last, bool still);
    // A moving start from the scans of the IMU's wait; false where they do not give one.
    bool startFromMotion();
    // Drops the wait's first `seconds` of IMU samples and the scans that begin before the rest.
    void moveStartWindow(double seconds);
    void processScan(const core::PointCloud& scan, int64_t endNs);
    // Drops the filter, map and trajectory of a start from motion that met a blank scan too
    // soon (LioConfig::abandonStartWithinSeconds); the next start comes from the scans after.
    void abandonStart(const std::string& why);
    void insertAtInitialPose(const core::PointCloud& scan);
    // The point, if it is finite (else counted) and beyond the blind distance.
    std::optional<Eigen::Vector3d> usable(const core::LidarPoint& point);
    static constexpr size_t kMaxWaitingScans = 30;
    // How fast a hand-held rig may turn, move and change speed: what a gap in the IMU leaves
    // unknown, per second of gap.
    static constexpr double kGapRotationRate = 1.0;  // rad/s
    static constexpr double kGapSpeed = 1.0;         // m/s
    static constexpr double kGapAcceleration = 2.0;  // m/s^2
    // Propagates the filter to `untilNs`, using and consuming the IMU samples up to it.
    std::vector<PoseAt> propagateTo(int64_t untilNs);
    // The second start (LioConfig::secondStartAfterSeconds, second_start.cpp): every message
    // is kept as it came, until the first start has learnt the offset or cannot.
    using KeptMessage = std::variant<core::Imu, core::PointCloud>;
    void keepForSecondStart(KeptMessage message, int64_t stampNs);
    void stopKeeping();
    // Once per scan: whether the offset across the vertical has settled (or time is up).
    bool learntTheAccelBias();
    void makeSecondStartIfDue();
    int64_t lastBiasLookNs_ = 0;
    std::vector<KeptMessage> kept_;
    bool keeping_ = true;
    int64_t keptFromNs_ = -1;
    int64_t secondStartFromNs_ = 0;  // the still start's filter time; 0: no second start due
    // The offset across the vertical (IMU frame) after each scan of the last
    // secondStartSettledSeconds, to tell when it has settled.
    std::deque<std::pair<int64_t, Eigen::Vector3d>> recentAccelBias_;
    std::optional<Eigen::Vector3d> learntAccelBias_;  // the second start's
    std::optional<SecondStartReport> secondStart_;

    LioConfig config_;
    VoxelMap map_;
    std::optional<Ieskf> filter_;
    int64_t filterTimeNs_ = 0;
    std::deque<ImuSample> imu_;
    struct WaitingScan {
        core::PointCloud scan;
        int64_t endNs;  // the time of its last point: found once, when it arrives
    };
    std::deque<WaitingScan> scans_;
    ImuSample lastImu_{};
    bool haveImu_ = false;
    int64_t lastScanEndNs_ = 0;
    bool mapEmpty_ = true;
    void keepPoints(const std::vector<UncertainPoint>& world);
    std::vector<Eigen::Vector3f> keptPoints_;
    std::unordered_set<Eigen::Vector3i, VoxelKeyHash> keptCells_;
    bool startedStill_ = false;
    int64_t firstImuNs_ = 0;
    int64_t settledAtNs_ = 0;   // after a moving start: when the IMU's own noise applies again
    int64_t abandonableUntilNs_ = 0;  // after a start from motion: see abandonStartWithinSeconds
    std::string firstBootstrapFailure_;
    size_t stillFrom_ = 0;      // in imu_, before the filter starts: the current still run
    int64_t stillStartNs_ = 0;  // of the run the filter started from
    Trajectory trajectory_;
    std::vector<ScanStats> stats_;
    LioWarnings warnings_;
};

}  // namespace livgm::mapping
