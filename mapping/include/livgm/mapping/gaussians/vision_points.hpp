// SPDX-License-Identifier: MIT
// The vision-only start of the paper's Case I: the sparse points structure from motion gives,
// found in the camera frames alone. 3D-GS starts from COLMAP's points; with the frames' poses
// known (from the LIO, as COLMAP's point_triangulator is given them) what is left of SfM is
// finding corners, matching them along the epipolar line in a nearby frame, confirming the
// match in a third frame and triangulating the three rays. So the points lie where the images
// have texture and the views have parallax, with the depth error that pixel matching leaves,
// and nowhere a camera cannot tell where a surface is: no LiDAR point goes into them.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/keyframes.hpp"

namespace livgm::mapping::gaussians {

struct VisionPointsOptions {
    int cornersPerFrame = 200;  // Shi-Tomasi corners sought in each reference frame
    int patchRadius = 3;        // matched patches are (2r+1)² pixels
    double minScore = 0.9;      // zero-mean normalised cross-correlation of a match
    // The best score on the epipolar line must beat the best one more than 2 px away from it by
    // this much: repeated texture (bricks, tiles) matches in several places and is dropped, as
    // a ratio test drops it in SfM.
    double uniquenessMargin = 0.05;
    double nearM = 0.3, farM = 60;  // depths searched along a ray
    double matchBaselineM = 0.1;  // the frame matched against: at least this far from the reference
    double checkBaselineM = 0.25;  // the frame that confirms the match: at least this far
    double maxReprojectionPx = 1.0;
    double minTriangulationDeg = 1.5;  // COLMAP's default: rays closer than this fix no depth
    size_t maxPoints = 3000;           // "a few thousand": drawn at random (seeded) when more
    uint64_t seed = 1;
};

// Points with the colour the reference frame saw there (linear RGB, 0..1), as COLMAP's points
// carry theirs and 3D-GS starts its colours from them.
struct VisionPoints {
    std::vector<Eigen::Vector3f> positions, colours;
};

struct VisionPointsStats {
    size_t referenceFrames = 0, corners = 0, matched = 0, triangulated = 0;
};

// Frames in time order, all of one camera. Deterministic for a given seed whatever the pool.
VisionPoints visionPoints(const std::vector<Keyframe>& frames, const VisionPointsOptions& options,
                          core::WorkerPool& pool, VisionPointsStats* stats = nullptr);

}  // namespace livgm::mapping::gaussians
