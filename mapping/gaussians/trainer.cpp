// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <sstream>

#include "livgm/mapping/eval/image_metrics.hpp"
#include "adam.hpp"
#include "livgm/mapping/gaussians/densifier.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"

namespace livgm::mapping::gaussians {
namespace {

// True when no value is NaN or infinite: an exponent of all ones, found with integer ops that
// vectorise (a float reduction would not, without reordering the sum).
bool allFinite(const std::vector<float>& v) {
    uint32_t any = 0;
    for (float x : v) {
        uint32_t bits;
        std::memcpy(&bits, &x, sizeof bits);
        any |= uint32_t((bits & 0x7f800000u) == 0x7f800000u);
    }
    return any == 0;
}

bool allFinite(const GaussianCloud& c) {
    bool ok = allFinite(c.opacityLogit) && allFinite(c.sh);
    for (int k = 0; k < 3; ++k) ok = ok && allFinite(c.mean[k]) && allFinite(c.logScale[k]);
    for (int k = 0; k < 4; ++k) ok = ok && allFinite(c.rotation[k]);
    return ok;
}

// "the <group> of Gaussian <i>" for the first value of `c` that is not finite.
std::optional<std::string> firstNonFinite(const GaussianCloud& c) {
    const auto scan = [](const std::vector<float>& v, size_t stride, const char* group) -> std::optional<std::string> {
        for (size_t k = 0; k < v.size(); ++k)
            if (!std::isfinite(v[k])) return std::string(group) + " of Gaussian " + std::to_string(k / stride);
        return std::nullopt;
    };
    std::optional<std::string> found;
    for (int k = 0; k < 3 && !found; ++k) found = scan(c.mean[k], 1, "the position");
    for (int k = 0; k < 3 && !found; ++k) found = scan(c.logScale[k], 1, "the scale");
    for (int k = 0; k < 4 && !found; ++k) found = scan(c.rotation[k], 1, "the rotation");
    if (!found) found = scan(c.opacityLogit, 1, "the opacity");
    if (!found) found = scan(c.sh, size_t(3) * c.coefficients(), "the colour (SH)");
    return found;
}

// The depth term of TrainOptions::depthWeight on one render: returns its value and writes its
// gradient with respect to Σ z·α·T. With r = S − D, L = w·mean(|r| / D) over the m pixels with a
// depth, so ∂L/∂S = w·sign(r) / (m·D).
double addDepthLoss(const RenderedImage<float>& image, const std::vector<float>& lidarDepth, double weight,
                    std::vector<float>& depthGradient) {
    const size_t n = lidarDepth.size();
    depthGradient.assign(n, 0.0f);
    const size_t m = size_t(std::count_if(lidarDepth.begin(), lidarDepth.end(), [](float d) { return d > 0; }));
    if (m == 0) return 0;
    const float scale = float(weight / double(m));
    double sum = 0;
    for (size_t p = 0; p < n; ++p) {
        const float d = lidarDepth[p];
        if (d <= 0) continue;
        const float r = image.depthSum[p] - d;
        sum += std::abs(r) / d;
        depthGradient[p] = scale * (r > 0 ? 1.0f : r < 0 ? -1.0f : 0.0f) / d;
    }
    return weight * sum / double(m);
}

}  // namespace

double sceneExtent(const std::vector<Keyframe>& frames) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& f : frames) mean += f.pose.centreInWorld().cast<double>();
    mean /= double(std::max<size_t>(frames.size(), 1));
    double largest = 0;
    for (const auto& f : frames)
        largest = std::max(largest, (f.pose.centreInWorld().cast<double>() - mean).norm());
    return 1.1 * std::max(largest, 0.1);
}

void growTrainerState(TrainerState& state, size_t added, int shDegree) {
    // The moments follow trainGaussians' fixed order of its Adams: 3 mean, 3 scale, 4 rotation,
    // opacity, the colour with all SH values of a Gaussian together, then the background. A group never
    // stepped (or cleared by an opacity reset) has none and starts whole later.
    constexpr size_t kColourGroup = 11;
    // The background's Adam comes last and has 3 values, whatever the cloud's size.
    for (size_t k = 0; k < std::min(state.moments.size(), 2 * (kColourGroup + 1)); ++k) {
        auto& m = state.moments[k];
        const size_t stride = k / 2 == kColourGroup ? size_t(3) * shCoefficients(shDegree) : 1;
        if (!m.empty()) m.resize(m.size() + added * stride, 0.0f);
    }
    auto& screen = state.screen;
    if (!screen.visibleViews.empty()) {
        const size_t n = screen.visibleViews.size() + added;
        screen.screenGradient.resize(n, 0.0f), screen.visibleViews.resize(n, 0), screen.maxRadiusPx.resize(n, 0.0f);
    }
}

TrainRun trainGaussians(GaussianCloud& cloud, const std::vector<Keyframe>& frames, core::WorkerPool& pool,
                        const TrainOptions& options, const std::function<void(const IterationStats&)>& onIteration,
                        TrainerState* state) {
    TrainRun run;
    auto& history = run.history;
    for (const auto& f : frames) run.poses.push_back(f.pose);
    if (frames.empty() || cloud.size() == 0) return run;
    auto& poses = run.poses;
    Rasterizer raster(pool);
    GaussianCloud gradients;
    std::array<Adam, 3> meanAdam, scaleAdam;
    std::array<Adam, 4> rotationAdam;
    Adam opacityAdam, colourAdam, backgroundAdam;
    const double extent = sceneExtent(frames);
    std::mt19937_64 random(options.seed);
    std::vector<size_t> order;
    std::vector<float> lossGradient, ssimGrad, depthGradient;
    FloatImage rendered, target;
    // Structure control changes the structure: a case that keeps it fixed does not densify.
    const DensifyOptions& densify = options.densify;
    const bool densifying = densify.enabled && options.optimisePositions;
    const int densifyLast = densifyUntil(densify, options.iterations);
    DensifyOptions round = densify;
    if (options.memoryBudgetBytes > 0) {
        const size_t cap = gaussiansWithinBudget(options.memoryBudgetBytes, cloud.shDegree);
        round.maxGaussians = round.maxGaussians > 0 ? std::min(round.maxGaussians, cap) : cap;
    }
    DensifyStats<float> screen;
    bool opacitiesReset = false;
    // Each frame's current pose (in run.poses) has its own Adam state: a frame is seen once an
    // epoch.
    std::vector<Adam> poseAdam(options.refinePoses ? frames.size() : 0);
    std::vector<int> poseSteps(poseAdam.size(), 0);
    Eigen::Matrix<float, 6, 1> poseGradient = Eigen::Matrix<float, 6, 1>::Zero();
    // Every Adam in one fixed order: what a checkpoint's moments follow.
    std::vector<Adam*> adams;
    for (auto& a : meanAdam) adams.push_back(&a);
    for (auto& a : scaleAdam) adams.push_back(&a);
    for (auto& a : rotationAdam) adams.push_back(&a);
    adams.push_back(&opacityAdam), adams.push_back(&colourAdam), adams.push_back(&backgroundAdam);
    int first = 1;
    if (state && state->iteration > 0) {
        first = state->iteration + 1;
        std::istringstream(state->random) >> random;
        // A state of other frames is not this run's: keep only what indexes these.
        for (uint64_t i : state->order)
            if (i < frames.size()) order.push_back(size_t(i));
        for (size_t k = 0; k < adams.size() && 2 * k + 1 < state->moments.size(); ++k) {
            adams[k]->firstMoments() = state->moments[2 * k];
            adams[k]->secondMoments() = state->moments[2 * k + 1];
        }
        if (state->poses.size() == poses.size()) poses = state->poses;
        for (size_t k = 0; k < poseAdam.size() && 2 * k + 1 < state->poseMoments.size(); ++k) {
            poseAdam[k].firstMoments() = state->poseMoments[2 * k];
            poseAdam[k].secondMoments() = state->poseMoments[2 * k + 1];
        }
        if (state->poseSteps.size() == poseSteps.size()) poseSteps = state->poseSteps;
        screen = state->screen;
        opacitiesReset = state->opacitiesReset;
    }
    if (first == 1) setStartingBackground(cloud, frames, options);
    std::vector<float> background(3), backgroundGradient(3);
    const int last = options.stopAfter > 0 ? std::min(options.stopAfter, options.iterations) : options.iterations;
    int it = first;
    for (; it <= last; ++it) {
        const auto started = std::chrono::steady_clock::now();
        if (order.empty()) {
            order.resize(frames.size());
            std::iota(order.begin(), order.end(), size_t(0));
            std::shuffle(order.begin(), order.end(), random);
        }
        const size_t index = order.back();
        const Keyframe& frame = frames[index];
        order.pop_back();
        RenderSettings settings;
        settings.shDegree = std::min(cloud.shDegree, (it - 1) / std::max(options.shIncreaseEvery, 1));
        const auto& image = raster.forward(cloud, frame.camera, poses[index], settings);
        const size_t n = image.colour.size();
        lossGradient.resize(n);
        const double lambda = options.lambdaDssim;
        double l1 = 0;
        for (size_t k = 0; k < n; ++k) {
            const float d = image.colour[k] - frame.rgb[k];
            l1 += std::abs(d);
            lossGradient[k] = float(1 - lambda) * (d > 0 ? 1.0f : d < 0 ? -1.0f : 0.0f) / float(n);
        }
        double loss = (1 - lambda) * l1 / double(n);
        if (lambda > 0) {
            rendered.width = target.width = frame.camera.width;
            rendered.height = target.height = frame.camera.height;
            rendered.channels = target.channels = 3;
            rendered.data.assign(image.colour.begin(), image.colour.end());
            target.data = frame.rgb;
            const auto s = ssimGradient(rendered, target, ssimGrad);
            if (s.isOk()) {
                loss += lambda * (1 - s.value());
                for (size_t k = 0; k < n; ++k) lossGradient[k] -= float(lambda) * ssimGrad[k];
            }
        }
        const bool depthTerm = options.depthWeight > 0 && frame.depth.size() == image.depthSum.size();
        if (depthTerm) loss += addDepthLoss(image, frame.depth, options.depthWeight, depthGradient);
        if (options.learnBackground) {
            // The background shows through what transmittance is left: ∂C/∂background = 1 − alpha.
            for (size_t c = 0; c < 3; ++c) {
                double sum = 0;
                const float* g = lossGradient.data() + c * image.alpha.size();
                for (size_t p = 0; p < image.alpha.size(); ++p) sum += double(g[p]) * (1.0 - image.alpha[p]);
                backgroundGradient[c] = float(sum);
            }
        }
        raster.backward({lossGradient.data(), nullptr, depthTerm ? depthGradient.data() : nullptr}, gradients,
                        options.refinePoses ? &poseGradient : nullptr,
                        densifying && it <= densifyLast ? &screen : nullptr);
        // A value that is not finite would spread through Adam into every parameter it
        // touches: stop here, before any step, and say where it came from.
        if (!std::isfinite(loss) || !allFinite(gradients) || !poseGradient.allFinite() ||
            !allFinite(backgroundGradient)) {
            const auto badGradient = firstNonFinite(gradients);
            const auto badValue = firstNonFinite(cloud);
            run.stopped = "iteration " + std::to_string(it) + ": " +
                          (!std::isfinite(loss) ? std::string("the loss") :
                           badGradient          ? "the gradient of " + *badGradient :
                           !allFinite(backgroundGradient) ? std::string("the background's gradient") :
                                                  std::string("the pose gradient of frame ") + std::to_string(index)) +
                          " is not finite" +
                          (badValue ? "; " + *badValue + " is not finite" : std::string()) +
                          "; training stopped with the map of iteration " + std::to_string(it - 1);
            break;
        }
        if (options.refinePoses) {
            // Adam moves the 6 tangent values; the step is applied on the left and the
            // parameter starts again from zero, so the moments carry the direction.
            std::vector<float> zero(6, 0.0f), g(poseGradient.data(), poseGradient.data() + 6);
            poseAdam[index].step(zero, g, 1.0, ++poseSteps[index], [&](size_t k) {
                return float(k < 3 ? options.poseTranslationLr : options.poseRotationLr);
            });
            poses[index] = poses[index].leftPerturbed(Eigen::Map<const Eigen::Matrix<float, 6, 1>>(zero.data()));
        }
        // Position rate: exponential from the first to the final value over the run.
        const double progress = double(it - 1) / std::max(options.iterations - 1, 1);
        const double positionRate =
            extent * options.positionLr *
            std::pow(options.positionLrFinal / options.positionLr, progress);
        if (options.optimisePositions)
            for (int k = 0; k < 3; ++k) meanAdam[k].step(cloud.mean[k], gradients.mean[k], positionRate, it);
        if (options.optimiseShape) {
            for (int k = 0; k < 3; ++k) scaleAdam[k].step(cloud.logScale[k], gradients.logScale[k], options.scaleLr, it);
            for (int k = 0; k < 4; ++k)
                rotationAdam[k].step(cloud.rotation[k], gradients.rotation[k], options.rotationLr, it);
        }
        if (options.optimiseOpacity)
            opacityAdam.step(cloud.opacityLogit, gradients.opacityLogit, options.opacityLr, it);
        if (options.optimiseColour) {
            // The DC term at the colour rate, the higher bands 20× slower (3DGS's lr / 20).
            const size_t stride = size_t(3) * cloud.coefficients();
            colourAdam.step(cloud.sh, gradients.sh, options.colourLr, it,
                            [stride](size_t i) { return i % stride < 3 ? 1.0f : 0.05f; });
        }
        if (options.learnBackground) {
            std::copy(cloud.background.begin(), cloud.background.end(), background.begin());
            backgroundAdam.step(background, backgroundGradient, options.backgroundLr, it);
            for (size_t c = 0; c < 3; ++c) cloud.background[c] = std::clamp(background[c], 0.0f, 1.0f);
        }
        IterationStats s;
        if (densifying && it <= densifyLast) {
            if (it > densify.fromIteration && it % densify.every == 0) {
                const auto r = densifyAndPrune(cloud, screen, extent, round, opacitiesReset, random);
                for (auto& a : meanAdam) a.remap(r.sourceOf, 1);
                for (auto& a : scaleAdam) a.remap(r.sourceOf, 1);
                for (auto& a : rotationAdam) a.remap(r.sourceOf, 1);
                opacityAdam.remap(r.sourceOf, 1);
                colourAdam.remap(r.sourceOf, size_t(3) * cloud.coefficients());
                screen.reset(cloud.size());
                s.cloned = r.cloned, s.split = r.split, s.pruned = r.pruned, s.heldBack = r.heldBack;
            }
            if (densify.opacityResetEvery > 0 && it % densify.opacityResetEvery == 0) {
                resetOpacity(cloud, densify.opacityResetValue);
                opacityAdam.clear();
                opacitiesReset = true;
            }
        }
        s.iteration = it;
        s.gaussians = cloud.size();
        s.loss = loss;
        s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        history.push_back(s);
        if (onIteration) onIteration(s);
    }
    if (state) {
        state->iteration = it - 1;  // the last one done (a stopped run did not do `it`)
        std::ostringstream text;
        text << random;
        state->random = text.str();
        state->order.assign(order.begin(), order.end());
        state->moments.clear();
        for (auto* a : adams) state->moments.push_back(a->firstMoments()), state->moments.push_back(a->secondMoments());
        state->poses = poses;
        state->poseMoments.clear();
        for (auto& a : poseAdam) state->poseMoments.push_back(a.firstMoments()), state->poseMoments.push_back(a.secondMoments());
        state->poseSteps = poseSteps;
        state->screen = screen;
        state->opacitiesReset = opacitiesReset;
    }
    return run;
}

std::vector<double> framePsnr(const GaussianCloud& cloud, const std::vector<Keyframe>& frames, core::WorkerPool& pool) {
    Rasterizer raster(pool);
    std::vector<double> out;
    for (const auto& f : frames) {
        const auto& image = raster.forward(cloud, f.camera, f.pose, {});
        FloatImage a{f.camera.width, f.camera.height, 3, image.colour}, b{f.camera.width, f.camera.height, 3, f.rgb};
        for (auto& v : a.data) v = std::clamp(v, 0.0f, 1.0f);
        const auto p = psnr(a, b);
        out.push_back(p.isOk() ? p.value() : 0.0);
    }
    return out;
}

void setStartingBackground(GaussianCloud& cloud, const std::vector<Keyframe>& frames, const TrainOptions& options) {
    const auto start = options.background ? *options.background : meanColour(frames);
    for (size_t c = 0; c < 3; ++c) cloud.background[c] = float(std::clamp(start[c], 0.0, 1.0));
}

std::array<double, 3> meanColour(const std::vector<Keyframe>& frames) {
    std::array<double, 3> sum{0, 0, 0};
    double pixels = 0;
    for (const auto& f : frames) {
        const size_t plane = size_t(f.camera.width) * size_t(f.camera.height);
        if (f.rgb.size() != 3 * plane) continue;
        for (size_t c = 0; c < 3; ++c)
            sum[c] += std::accumulate(f.rgb.begin() + c * plane, f.rgb.begin() + (c + 1) * plane, 0.0);
        pixels += double(plane);
    }
    for (auto& v : sum) v = pixels > 0 ? v / pixels : 0.0;
    return sum;
}

}  // namespace livgm::mapping::gaussians
