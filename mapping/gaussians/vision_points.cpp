// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/vision_points.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>

namespace livgm::mapping::gaussians {
namespace {

// A frame as matching sees it: grey levels, the intrinsics and the pose.
struct GreyFrame {
    cv::Mat grey;  // CV_32F
    const Keyframe* frame;

    Eigen::Vector3d centre() const { return frame->pose.centreInWorld().cast<double>(); }
    Eigen::Matrix3d rotation() const { return frame->pose.rotation.cast<double>(); }
    Eigen::Vector3d translation() const { return frame->pose.translation.cast<double>(); }
    // The world direction of pixel (u, v), scaled to unit depth along the optical axis.
    Eigen::Vector3d ray(const Eigen::Vector2d& px) const {
        const auto& c = frame->camera;
        return rotation().transpose() *
               Eigen::Vector3d((px.x() - c.cx) / c.fx, (px.y() - c.cy) / c.fy, 1);
    }
    // Pixel of a point given in this camera's frame; empty behind the camera.
    std::optional<Eigen::Vector2d> pixelOfCameraPoint(const Eigen::Vector3d& p) const {
        if (p.z() < 1e-3) return std::nullopt;
        const auto& c = frame->camera;
        return Eigen::Vector2d(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
    }
    std::optional<Eigen::Vector2d> pixelOf(const Eigen::Vector3d& world) const {
        return pixelOfCameraPoint(rotation() * world + translation());
    }
};

GreyFrame greyOf(const Keyframe& k) {
    const int w = k.camera.width, h = k.camera.height;
    const size_t plane = size_t(w) * size_t(h);
    GreyFrame g{cv::Mat(h, w, CV_32F), &k};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * size_t(w) + size_t(x);
            g.grey.at<float>(y, x) = (k.rgb[i] + k.rgb[plane + i] + k.rgb[2 * plane + i]) / 3;
        }
    return g;
}

// Image positions are the projection's: pixel (i, j) covers [i, i+1) × [j, j+1), its centre
// at (i + 0.5, j + 0.5), as the rasterizer and the simulated camera have it.

// The frame's colour at the pixel that holds `px`.
Eigen::Vector3f colourAt(const Keyframe& k, const Eigen::Vector2d& px) {
    const int x = std::clamp(int(std::floor(px.x())), 0, k.camera.width - 1);
    const int y = std::clamp(int(std::floor(px.y())), 0, k.camera.height - 1);
    const size_t plane = size_t(k.camera.width) * size_t(k.camera.height),
                 i = size_t(y) * size_t(k.camera.width) + size_t(x);
    return {k.rgb[i], k.rgb[plane + i], k.rgb[2 * plane + i]};
}

// A (2r+1)² patch, bilinearly sampled and made zero-mean, unit-norm: the dot product of two
// is their normalised cross-correlation. Empty where it leaves the image or has no texture.
class Patch {
  public:
    static std::optional<Patch> at(const cv::Mat& grey, const Eigen::Vector2d& position, int r) {
        const Eigen::Vector2d centre = position - Eigen::Vector2d(0.5, 0.5);  // in pixel indices
        if (centre.x() < r + 1 || centre.y() < r + 1 || centre.x() > grey.cols - r - 2 ||
            centre.y() > grey.rows - r - 2)
            return std::nullopt;
        Patch p;
        p.values_.reserve(size_t((2 * r + 1) * (2 * r + 1)));
        const int x0 = int(std::floor(centre.x())), y0 = int(std::floor(centre.y()));
        const float fx = float(centre.x() - x0), fy = float(centre.y() - y0);
        for (int dy = -r; dy <= r; ++dy) {
            const float* row0 = grey.ptr<float>(y0 + dy);
            const float* row1 = grey.ptr<float>(y0 + dy + 1);
            for (int dx = -r; dx <= r; ++dx) {
                const int x = x0 + dx;
                const float top = row0[x] + fx * (row0[x + 1] - row0[x]);
                const float bottom = row1[x] + fx * (row1[x + 1] - row1[x]);
                p.values_.push_back(top + fy * (bottom - top));
            }
        }
        const float mean =
            std::accumulate(p.values_.begin(), p.values_.end(), 0.0f) / float(p.values_.size());
        float norm = 0;
        for (float& v : p.values_) v -= mean, norm += v * v;
        // Below a grey level's 1/255 of spread per pixel, a patch is flat: noise, not texture.
        if (norm < float(p.values_.size()) * 1.5e-5f) return std::nullopt;
        for (float& v : p.values_) v /= std::sqrt(norm);
        return p;
    }
    double correlation(const Patch& other) const {
        return std::inner_product(values_.begin(), values_.end(), other.values_.begin(), 0.0);
    }

  private:
    std::vector<float> values_;
};

struct EpipolarMatch {
    double inverseDepth;
    Eigen::Vector2d pixel;
};

// The depth of reference pixel `px` by the patch that matches best along its epipolar line in
// `other`, if it is good and unique enough.
std::optional<EpipolarMatch> matchAlongEpipolar(const GreyFrame& ref, const Patch& patch,
                                                const Eigen::Vector2d& px, const GreyFrame& other,
                                                const VisionPointsOptions& o) {
    // A point of the ray at inverse depth ρ is centre + ray/ρ; in `other`, ρ·q + m (homogeneous),
    // so its pixel runs along a line as ρ goes.
    const Eigen::Vector3d q = other.rotation() * ref.centre() + other.translation();
    const Eigen::Vector3d m = other.rotation() * ref.ray(px);
    const double rhoNear = 1 / o.nearM, rhoFar = 1 / o.farM;
    const auto ends = std::make_pair(other.pixelOfCameraPoint(rhoFar * q + m),
                                     other.pixelOfCameraPoint(rhoNear * q + m));
    if (!ends.first || !ends.second) return std::nullopt;
    const double length = (*ends.second - *ends.first).norm();
    const int samples = std::clamp(int(2 * length), 3, 4000);  // half-pixel steps
    std::vector<double> scores(size_t(samples), -1);
    // Zero where a sample falls behind the camera: its score stays -1, but the uniqueness test
    // below reads every pixel.
    std::vector<Eigen::Vector2d> pixels(static_cast<size_t>(samples), Eigen::Vector2d::Zero());
    for (int i = 0; i < samples; ++i) {
        const double rho = rhoFar + (rhoNear - rhoFar) * i / (samples - 1);
        const auto p = other.pixelOfCameraPoint(rho * q + m);
        if (!p) continue;
        pixels[size_t(i)] = *p;
        if (const auto candidate = Patch::at(other.grey, *p, o.patchRadius))
            scores[size_t(i)] = patch.correlation(*candidate);
    }
    const size_t best = size_t(std::max_element(scores.begin(), scores.end()) - scores.begin());
    if (scores[best] < o.minScore || best == 0 || best + 1 == scores.size()) return std::nullopt;
    double elsewhere = -1;
    for (size_t i = 0; i < scores.size(); ++i)
        if ((pixels[i] - pixels[best]).norm() > 2) elsewhere = std::max(elsewhere, scores[i]);
    if (scores[best] - elsewhere < o.uniquenessMargin) return std::nullopt;
    // Sub-sample: the parabola through the best score and its neighbours.
    const double l = scores[best - 1], c = scores[best], r = scores[best + 1];
    const double curvature = l - 2 * c + r;
    const double shift = curvature < 0 ? std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5) : 0;
    const double rho = rhoFar + (rhoNear - rhoFar) * (double(best) + shift) / (samples - 1);
    const auto pixel = other.pixelOfCameraPoint(rho * q + m);
    if (!pixel) return std::nullopt;
    return EpipolarMatch{rho, *pixel};
}

// Where `patch` is best matched within ±2 px of `guess` in `frame`, if good enough there and
// not at the window's edge (the match would be outside it).
std::optional<Eigen::Vector2d> matchNear(const GreyFrame& frame, const Patch& patch,
                                         const Eigen::Vector2d& guess,
                                         const VisionPointsOptions& o) {
    constexpr int kSteps = 4;  // half-pixel steps each way
    double bestScore = -1;
    int bx = 0, by = 0;
    for (int dy = -kSteps; dy <= kSteps; ++dy)
        for (int dx = -kSteps; dx <= kSteps; ++dx) {
            const auto candidate =
                Patch::at(frame.grey, guess + 0.5 * Eigen::Vector2d(dx, dy), o.patchRadius);
            if (!candidate) continue;
            const double s = patch.correlation(*candidate);
            if (s > bestScore) bestScore = s, bx = dx, by = dy;
        }
    if (bestScore < o.minScore || std::abs(bx) == kSteps || std::abs(by) == kSteps)
        return std::nullopt;
    return guess + 0.5 * Eigen::Vector2d(bx, by);
}

struct Observation {
    const GreyFrame* frame;
    Eigen::Vector2d pixel;
};

// The point nearest to all the rays in the least-squares sense, if it reprojects within the
// bound in each view and the outer rays meet at a wide enough angle.
std::optional<Eigen::Vector3d> triangulate(const std::vector<Observation>& views,
                                           const VisionPointsOptions& o) {
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& v : views) {
        const Eigen::Vector3d d = v.frame->ray(v.pixel).normalized();
        const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - d * d.transpose();
        a += across, b += across * v.frame->centre();
    }
    const Eigen::Vector3d x = a.ldlt().solve(b);
    const Eigen::Vector3d first = (x - views.front().frame->centre()).normalized();
    const Eigen::Vector3d last = (x - views.back().frame->centre()).normalized();
    const double angleDeg = std::acos(std::clamp(first.dot(last), -1.0, 1.0)) * 180 / M_PI;
    if (!x.allFinite() || angleDeg < o.minTriangulationDeg) return std::nullopt;
    for (const auto& v : views) {
        const auto p = v.frame->pixelOf(x);
        if (!p || (*p - v.pixel).norm() > o.maxReprojectionPx) return std::nullopt;
    }
    return x;
}

// The first frame after `from` whose centre is at least `baselineM` from frame `from`'s,
// within `maxAhead` frames and facing within 30° of it.
std::optional<size_t> partnerOf(const std::vector<GreyFrame>& frames, size_t from, size_t after,
                                double baselineM) {
    constexpr size_t kMaxAhead = 8;
    const Eigen::Vector3d axis = frames[from].rotation().row(2).transpose();
    for (size_t j = after + 1; j < frames.size() && j <= from + kMaxAhead; ++j) {
        if ((frames[j].centre() - frames[from].centre()).norm() < baselineM) continue;
        if (axis.dot(frames[j].rotation().row(2).transpose()) < std::cos(30 * M_PI / 180))
            return std::nullopt;
        return j;
    }
    return std::nullopt;
}

}  // namespace

VisionPoints visionPoints(const std::vector<Keyframe>& frames, const VisionPointsOptions& o,
                          core::WorkerPool& pool, VisionPointsStats* stats) {
    std::vector<GreyFrame> grey(frames.size());
    pool.parallelFor(frames.size(), [&](size_t i, unsigned) { grey[i] = greyOf(frames[i]); });
    struct PerFrame {
        VisionPoints points;
        VisionPointsStats stats;
    };
    std::vector<PerFrame> found(frames.size());
    pool.parallelFor(frames.size(), [&](size_t a, unsigned) {
        const auto b = partnerOf(grey, a, a, o.matchBaselineM);
        if (!b) return;
        const auto c = partnerOf(grey, a, *b, o.checkBaselineM);
        if (!c) return;
        auto& out = found[a];
        out.stats.referenceFrames = 1;
        std::vector<cv::Point2f> corners;
        cv::goodFeaturesToTrack(grey[a].grey, corners, o.cornersPerFrame, 0.01,
                                2 * o.patchRadius + 2);
        out.stats.corners = corners.size();
        for (const auto& corner : corners) {
            const Eigen::Vector2d px(corner.x + 0.5,
                                     corner.y + 0.5);  // OpenCV counts from pixel centres
            const auto patch = Patch::at(grey[a].grey, px, o.patchRadius);
            if (!patch) continue;
            const auto inB = matchAlongEpipolar(grey[a], *patch, px, grey[*b], o);
            if (!inB) continue;
            const auto guess =
                grey[*c].pixelOf(grey[a].centre() + grey[a].ray(px) / inB->inverseDepth);
            if (!guess) continue;
            const auto inC = matchNear(grey[*c], *patch, *guess, o);
            if (!inC) continue;
            ++out.stats.matched;
            const auto x =
                triangulate({{&grey[a], px}, {&grey[*b], inB->pixel}, {&grey[*c], *inC}}, o);
            if (!x) continue;
            ++out.stats.triangulated;
            out.points.positions.push_back(x->cast<float>());
            out.points.colours.push_back(colourAt(frames[a], px));
        }
    });
    VisionPoints all;
    VisionPointsStats total;
    for (const auto& f : found) {
        all.positions.insert(all.positions.end(), f.points.positions.begin(),
                             f.points.positions.end());
        all.colours.insert(all.colours.end(), f.points.colours.begin(), f.points.colours.end());
        total.referenceFrames += f.stats.referenceFrames, total.corners += f.stats.corners;
        total.matched += f.stats.matched, total.triangulated += f.stats.triangulated;
    }
    if (stats) *stats = total;
    if (all.positions.size() <= o.maxPoints) return all;
    std::vector<size_t> order(all.positions.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::mt19937_64 random(o.seed);
    std::shuffle(order.begin(), order.end(), random);
    order.resize(o.maxPoints);
    std::sort(order.begin(), order.end());  // the frames' order: local, as the other starts are
    VisionPoints kept;
    for (const size_t i : order)
        kept.positions.push_back(all.positions[i]), kept.colours.push_back(all.colours[i]);
    return kept;
}

}  // namespace livgm::mapping::gaussians
