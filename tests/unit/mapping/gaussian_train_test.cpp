// SPDX-License-Identifier: MIT
// The trainer's first form (issue 12, point 2): on frames rendered from known Gaussians, a map
// started from them with wrong colours and opacities learns the frames back, only the groups
// it is told to move move, and a run repeats bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "livgm/mapping/gaussians/initialisation.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"
#include "livgm/mapping/gaussians/spherical_harmonics.hpp"
#include "livgm/mapping/gaussians/train_checkpoint.hpp"
#include "livgm/mapping/gaussians/trainer.hpp"

#include "frames_along_x.hpp"

namespace livgm::mapping::gaussians {
namespace {

// A wall of coloured stripes at x = 3 m, seen by cameras at y = -0.3, 0, 0.3 looking along +x.
// `checkered`: cells along z too, the wall turned by 31 degrees, its upper half 0.4 m nearer and
// a floor, so that every direction of a camera pose changes the image (stripes alone say
// nothing of height, one plane mixes a turn with a shift). The turn matters: on a wall facing
// the camera, neighbouring Gaussians sit at the same depth and the smallest turn of the camera
// swaps their order in the blend, so the loss jumps instead of sloping.
struct Scene {
    GaussianCloud truth;
    std::vector<Keyframe> frames;
};

Scene stripes(core::WorkerPool& pool, bool checkered = false) {
    PlanePoints in;
    for (float y = -1.2f; y <= 1.2f; y += 0.05f)
        for (float z = -1; z <= 1; z += 0.05f)
            in.points.emplace_back(checkered ? (z > 0 ? 2.6f : 3.0f) + 0.6f * y : 3.0f, y, z),
                in.planeIds.push_back(checkered && z > 0);
    if (checkered)  // and a floor
        for (float y = -1.2f; y <= 1.2f; y += 0.05f)
            for (float x = 0.8f; x < 3; x += 0.05f) in.points.emplace_back(x, y, -1), in.planeIds.push_back(2);
    InitOptions options;
    options.opacity = 0.9;
    options.shDegree = 0;
    Scene s{gaussiansFromPlanePoints(in, options), {}};
    for (size_t i = 0; i < s.truth.size(); ++i) {
        int cell = int(std::floor(s.truth.mean[1][i] / 0.3f)) & 1;
        if (checkered) cell += 2 * (int(std::floor((s.truth.mean[2][i] + s.truth.mean[0][i]) / 0.25f)) & 1);
        const Eigen::Vector3f palette[4] = {{0.1f, 0.3f, 0.8f}, {0.9f, 0.6f, 0.1f}, {0.2f, 0.8f, 0.3f}, {0.8f, 0.2f, 0.5f}};
        for (int k = 0; k < 3; ++k) s.truth.shOf(i)[k] = float((palette[cell](k) - 0.5) / kShC0);
    }
    s.frames = testing::framesAlongX(s.truth, {96, 72, 50, 50, 48, 36}, pool);
    return s;
}

GaussianCloud disturbed(const GaussianCloud& truth) {
    GaussianCloud c = truth;
    std::fill(c.sh.begin(), c.sh.end(), 0.0f);                     // grey
    std::fill(c.opacityLogit.begin(), c.opacityLogit.end(), -2.2f);  // 0.1
    return c;
}

TEST(Trainer, LearnsTheFramesBackFromGreyAndFaint) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    GaussianCloud cloud = disturbed(s.truth);
    const double before = framePsnr(cloud, s.frames, pool)[1];
    TrainOptions o;
    o.iterations = 300;
    const auto history = trainGaussians(cloud, {s.frames[0], s.frames[2]}, pool, o).history;
    ASSERT_EQ(history.size(), 300u);
    EXPECT_LT(history.back().loss, 0.3 * history.front().loss);
    const double after = framePsnr(cloud, s.frames, pool)[1];  // the middle view: held out
    std::printf("held-out PSNR %.1f dB -> %.1f dB, loss %.4f -> %.4f\n", before, after,
                history.front().loss, history.back().loss);
    EXPECT_GT(after, before + 10);
    EXPECT_GT(after, 25);
}

// The wall fills the middle third of each frame; the rest is a sky no Gaussian covers. On 3DGS's
// fixed black background a map can only paint the sky with Gaussians it does not have; a learnt
// one finds the sky's colour, from the frames' mean colour where a fresh run starts.
TEST(Trainer, LearnsTheColourOfWhatNoGaussianCovers) {
    core::WorkerPool pool(2);
    Scene s = stripes(pool);
    const std::array<float, 3> sky{0.55f, 0.7f, 0.95f};
    s.truth.background = sky;
    Rasterizer raster(pool);
    for (auto& f : s.frames) f.rgb = raster.forward(s.truth, f.camera, f.pose, {}).colour;
    TrainOptions o;
    o.iterations = 300;
    o.densify.enabled = false;
    GaussianCloud learnt = disturbed(s.truth), black = disturbed(s.truth), mean = disturbed(s.truth);
    learnt.background = black.background = mean.background = {0, 0, 0};
    trainGaussians(learnt, {s.frames[0], s.frames[2]}, pool, o);
    TrainOptions fixedBlack = o;
    fixedBlack.learnBackground = false;
    fixedBlack.background = std::array<double, 3>{0, 0, 0};
    trainGaussians(black, {s.frames[0], s.frames[2]}, pool, fixedBlack);
    TrainOptions fixedMean = fixedBlack;
    fixedMean.background.reset();
    trainGaussians(mean, {s.frames[0], s.frames[2]}, pool, fixedMean);
    for (size_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(learnt.background[c], sky[c], 0.02) << "channel " << c;
        EXPECT_EQ(black.background[c], 0.0f);
        EXPECT_FLOAT_EQ(mean.background[c], float(meanColour({s.frames[0], s.frames[2]})[c]));
    }
    const double withSky = framePsnr(learnt, s.frames, pool)[1], onBlack = framePsnr(black, s.frames, pool)[1];
    std::printf("held-out PSNR with the learnt background %.1f dB, on black %.1f dB\n", withSky, onBlack);
    EXPECT_GT(withSky, 25);
    EXPECT_GT(withSky, onBlack + 5);
}

TEST(Trainer, MovesOnlyTheGroupsItIsToldToAndRepeatsExactly) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    TrainOptions o;
    o.iterations = 40;
    o.optimisePositions = false, o.optimiseShape = false;  // the paper's Case II
    GaussianCloud a = disturbed(s.truth), b = disturbed(s.truth);
    trainGaussians(a, s.frames, pool, o);
    trainGaussians(b, s.frames, pool, o);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(a.mean[k], s.truth.mean[k]);
        EXPECT_EQ(a.logScale[k], s.truth.logScale[k]);
    }
    EXPECT_NE(a.sh, disturbed(s.truth).sh);
    EXPECT_EQ(a.sh, b.sh);  // seeded, same thread count: bit for bit
    EXPECT_EQ(a.opacityLogit, b.opacityLogit);
}

// Every fourth Gaussian of the wall, grey and faint: the map has holes that colour alone cannot
// fill. With structure control the trainer grows Gaussians into them (and the run still
// repeats exactly); without it the same run stays behind.
TEST(Trainer, DensificationFillsASparseStartAndBeatsTheSameRunWithout) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    GaussianCloud sparse;
    sparse.shDegree = s.truth.shDegree;
    for (size_t i = 0; i < s.truth.size(); i += 4) {
        sparse.resize(sparse.size() + 1);
        const size_t j = sparse.size() - 1;
        for (int k = 0; k < 3; ++k) sparse.mean[k][j] = s.truth.mean[k][i], sparse.logScale[k][j] = s.truth.logScale[k][i];
        for (int k = 0; k < 4; ++k) sparse.rotation[k][j] = s.truth.rotation[k][i];
    }
    sparse = disturbed(sparse);
    TrainOptions o;
    o.iterations = 400;  // densifying until 200
    o.densify.fromIteration = 50;
    o.densify.every = 25;
    GaussianCloud grown = sparse, again = sparse, fixed = sparse;
    const auto history = trainGaussians(grown, {s.frames[0], s.frames[2]}, pool, o).history;
    trainGaussians(again, {s.frames[0], s.frames[2]}, pool, o);
    o.densify.enabled = false;
    trainGaussians(fixed, {s.frames[0], s.frames[2]}, pool, o);
    size_t cloned = 0, split = 0, pruned = 0;
    for (const auto& h : history) cloned += h.cloned, split += h.split, pruned += h.pruned;
    const double withDensify = framePsnr(grown, s.frames, pool)[1], without = framePsnr(fixed, s.frames, pool)[1];
    std::printf("%zu -> %zu Gaussians (%zu cloned, %zu split, %zu pruned); held-out PSNR %.1f dB with, %.1f dB without\n",
                sparse.size(), grown.size(), cloned, split, pruned, withDensify, without);
    EXPECT_EQ(history.back().gaussians, grown.size());
    EXPECT_GT(grown.size(), sparse.size() * 3 / 2);
    EXPECT_GT(withDensify, without + 2);
    EXPECT_EQ(grown.mean[0], again.mean[0]);
    EXPECT_EQ(grown.sh, again.sh);
}

// The paper's Case IV refines the frames' poses too: with the map right and the poses 2.7 cm
// and 0.4 degrees off, the photometric gradient brings each pose most of the way back.
TEST(Trainer, RefinesDisturbedFramePosesTowardsTheTruth) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool, true);
    std::vector<Keyframe> frames = s.frames;
    Eigen::Matrix<float, 6, 1> delta;
    delta << 0.02f, -0.015f, 0.01f, 0.004f, -0.003f, 0.005f;
    for (auto& f : frames) f.pose = f.pose.leftPerturbed(delta), delta = -delta;
    const auto error = [](const CameraPose& a, const CameraPose& b) {
        const Eigen::Matrix3f r = a.rotation * b.rotation.transpose();
        return std::pair{(a.translation - r * b.translation).norm(), Eigen::AngleAxisf(r).angle()};
    };
    TrainOptions o;
    o.iterations = 450;  // 150 steps a frame
    o.optimisePositions = o.optimiseShape = o.optimiseColour = o.optimiseOpacity = false;
    o.refinePoses = true;
    GaussianCloud cloud = s.truth;
    const auto run = trainGaussians(cloud, frames, pool, o);
    const auto& history = run.history;
    const auto& refined = run.poses;
    EXPECT_LT(history.back().loss, 0.2 * history.front().loss);
    ASSERT_EQ(refined.size(), frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
        const auto [t0, r0] = error(frames[i].pose, s.frames[i].pose);
        const auto [t1, r1] = error(refined[i], s.frames[i].pose);
        std::printf("frame %zu: %.1f mm, %.3f deg -> %.1f mm, %.3f deg\n", i, t0 * 1e3, r0 * 57.3, t1 * 1e3,
                    r1 * 57.3);
        EXPECT_LT(t1, 0.25 * t0);  // 4.4 mm at most here
        EXPECT_LT(r1, 0.4 * r0);   // 0.12 degrees at most here
    }
    EXPECT_EQ(cloud.mean[0], s.truth.mean[0]);  // the map itself was not to move
}

// A NaN in training (here a colour gone bad) stops the run before Adam spreads it, naming the
// iteration and the parameter; the map stays as the last good iteration left it.
TEST(Trainer, StopsAtAValueThatIsNotFiniteAndSaysWhichAndWhen) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    GaussianCloud cloud = disturbed(s.truth);
    const size_t bad = cloud.size() / 2;  // on the wall, in every view
    cloud.shOf(bad)[1] = std::nanf("");
    const GaussianCloud before = cloud;
    TrainOptions o;
    o.iterations = 20;
    const auto run = trainGaussians(cloud, s.frames, pool, o);
    std::printf("%s\n", run.stopped.c_str());
    EXPECT_TRUE(run.history.empty());
    EXPECT_NE(run.stopped.find("iteration 1:"), std::string::npos);
    EXPECT_NE(run.stopped.find("the colour (SH) of Gaussian " + std::to_string(bad)), std::string::npos);
    EXPECT_EQ(cloud.mean[0], before.mean[0]);
    EXPECT_EQ(cloud.opacityLogit, before.opacityLogit);
}

// A run cut at iteration 40, saved to a checkpoint file and read back, goes on to 80 exactly as
// the run that never stopped: the same Gaussians, grown the same way, and the same poses.
TEST(Trainer, ACheckpointedRunGoesOnExactlyWhereItStopped) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    TrainOptions o;
    o.iterations = 80;
    o.refinePoses = true;
    o.densify.fromIteration = 15, o.densify.every = 10, o.densify.opacityResetEvery = 30;
    GaussianCloud straight = disturbed(s.truth), resumed = straight;
    const auto whole = trainGaussians(straight, s.frames, pool, o);

    o.stopAfter = 40;
    TrainerState state;
    const auto firstHalf = trainGaussians(resumed, s.frames, pool, o, {}, &state);
    ASSERT_EQ(firstHalf.history.size(), 40u);
    ASSERT_EQ(state.iteration, 40);
    const std::string path = ::testing::TempDir() + "/checkpoint.bin";
    ASSERT_TRUE(writeCheckpoint(path, state, resumed.size()).isOk());
    auto read = readCheckpoint(path, resumed.size());
    ASSERT_TRUE(read.isOk()) << read.status().message();
    o.stopAfter = 0;
    const auto secondHalf = trainGaussians(resumed, s.frames, pool, o, {}, &read.value());
    ASSERT_EQ(secondHalf.history.size(), 40u);
    EXPECT_EQ(secondHalf.history.front().iteration, 41);
    EXPECT_EQ(read->iteration, 80);
    EXPECT_GT(straight.size(), disturbed(s.truth).size());  // it did densify
    EXPECT_EQ(resumed.mean[0], straight.mean[0]);
    EXPECT_EQ(resumed.sh, straight.sh);
    EXPECT_EQ(resumed.opacityLogit, straight.opacityLogit);
    EXPECT_EQ(resumed.background, straight.background);
    for (size_t i = 0; i < s.frames.size(); ++i) EXPECT_EQ(secondHalf.poses[i].translation, whole.poses[i].translation);

    // A checkpoint of another map, or a damaged one, is refused with the reason.
    const auto other = readCheckpoint(path, resumed.size() + 1);
    ASSERT_FALSE(other.isOk());
    EXPECT_NE(other.status().message().find("belongs to a map of"), std::string::npos);
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    const auto damaged = readCheckpoint(path, resumed.size());
    ASSERT_FALSE(damaged.isOk());
    EXPECT_NE(damaged.status().message().find("cut short"), std::string::npos) << damaged.status().message();
}

// livgm record --map: the LIO keeps points while the map trains, so Gaussians join a map in
// the middle of its training. They start with zero optimiser moments; the Gaussians already
// there keep theirs, and training goes on over the whole map.
TEST(Trainer, GaussiansThatJoinDuringTrainingStartFreshAndTheOthersKeepTheirMoments) {
    core::WorkerPool pool(2);
    const Scene s = stripes(pool);
    // The wall is laid out column by column from y = -1.2: its left half (y < 0) comes first.
    const GaussianCloud all = disturbed(s.truth);
    size_t half = 0;
    while (half < all.size() && all.mean[1][half] < 0) ++half;
    ASSERT_GT(half, 0u);
    ASSERT_LT(half, all.size());
    GaussianCloud cloud = all;
    cloud.resize(half);

    TrainOptions o;
    o.iterations = 300;
    o.stopAfter = 100;
    o.densify.enabled = false;
    TrainerState state;
    trainGaussians(cloud, s.frames, pool, o, {}, &state);
    ASSERT_EQ(state.iteration, 100);
    const auto momentsBefore = state.moments;

    cloud.append(all, half);
    growTrainerState(state, all.size() - half, cloud.shDegree);
    ASSERT_EQ(state.moments.size(), momentsBefore.size());
    // The last two are the background's: three values whatever the cloud's size, kept as they were.
    ASSERT_EQ(state.moments.size(), 26u);
    for (size_t k = 24; k < 26; ++k) EXPECT_EQ(state.moments[k], momentsBefore[k]) << "moment vector " << k;
    ASSERT_EQ(state.moments[24].size(), 3u);
    for (size_t k = 0; k < 24; ++k) {
        const size_t stride = k / 2 == 11 ? size_t(3) * cloud.coefficients() : 1;
        if (momentsBefore[k].empty()) continue;
        ASSERT_EQ(state.moments[k].size(), cloud.size() * stride) << "moment vector " << k;
        EXPECT_TRUE(std::equal(momentsBefore[k].begin(), momentsBefore[k].end(), state.moments[k].begin()));
        EXPECT_TRUE(std::all_of(state.moments[k].begin() + std::ptrdiff_t(momentsBefore[k].size()),
                                state.moments[k].end(), [](float v) { return v == 0; }));
    }
    const double grown = framePsnr(cloud, s.frames, pool)[1];
    o.stopAfter = 0;
    const auto rest = trainGaussians(cloud, s.frames, pool, o, {}, &state);
    ASSERT_EQ(rest.history.size(), 200u);
    EXPECT_TRUE(rest.stopped.empty()) << rest.stopped;
    const double after = framePsnr(cloud, s.frames, pool)[1];
    std::printf("PSNR with the right half just joined %.1f dB, after 200 more iterations %.1f dB\n", grown, after);
    EXPECT_GT(after, grown + 5);
    EXPECT_GT(after, 25);
}

}  // namespace
}  // namespace livgm::mapping::gaussians
