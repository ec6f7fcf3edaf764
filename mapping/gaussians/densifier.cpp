// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/densifier.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace livgm::mapping::gaussians {
namespace {

float largestScale(const GaussianCloud& c, size_t i) {
    return std::exp(std::max({c.logScale[0][i], c.logScale[1][i], c.logScale[2][i]}));
}

float opacityOf(const GaussianCloud& c, size_t i) { return 1.0f / (1.0f + std::exp(-c.opacityLogit[i])); }

// Appends Gaussian `i` of `from` to `to`.
void append(GaussianCloud& to, const GaussianCloud& from, size_t i) {
    for (int k = 0; k < 3; ++k) to.mean[k].push_back(from.mean[k][i]);
    for (int k = 0; k < 3; ++k) to.logScale[k].push_back(from.logScale[k][i]);
    for (int k = 0; k < 4; ++k) to.rotation[k].push_back(from.rotation[k][i]);
    to.opacityLogit.push_back(from.opacityLogit[i]);
    to.sh.insert(to.sh.end(), from.shOf(i), from.shOf(i) + 3 * from.coefficients());
}

}  // namespace

int densifyUntil(const DensifyOptions& options, int iterations) {
    return std::min(options.untilIteration, iterations / 2);
}

DensifyResult densifyAndPrune(GaussianCloud& cloud, const DensifyStats<float>& stats, double extent,
                              const DensifyOptions& options, bool pruneLarge, std::mt19937_64& random) {
    DensifyResult result;
    const size_t n = cloud.size();
    const bool haveStats = stats.visibleViews.size() == n;
    const auto meanGradient = [&](size_t i) {
        return haveStats && stats.visibleViews[i] > 0 ? stats.screenGradient[i] / float(stats.visibleViews[i])
                                                      : 0.0f;
    };
    const float splitAbove = float(options.percentDense * extent);
    const float tooLarge = float(options.pruneScale * extent);

    // Pruning first: a clone or half of a Gaussian about to be pruned would be pruned with it.
    std::vector<char> keep(n, 1);
    for (size_t i = 0; i < n; ++i) {
        if (opacityOf(cloud, i) < options.minOpacity || (pruneLarge && largestScale(cloud, i) > tooLarge)) {
            keep[i] = 0;
            ++result.pruned;
        }
    }
    std::vector<size_t> growing;
    for (size_t i = 0; i < n; ++i)
        if (keep[i] && meanGradient(i) >= options.gradientThreshold) growing.push_back(i);
    // The budget: a clone and a split each add one Gaussian; the largest gradients go first.
    if (options.maxGaussians > 0) {
        const size_t kept = n - result.pruned;
        const size_t room = options.maxGaussians > kept ? options.maxGaussians - kept : 0;
        if (growing.size() > room) {
            std::stable_sort(growing.begin(), growing.end(),
                             [&](size_t a, size_t b) { return meanGradient(a) > meanGradient(b); });
            result.heldBack = growing.size() - room;
            growing.resize(room);
            std::sort(growing.begin(), growing.end());
        }
    }
    std::vector<char> grows(n, 0);
    for (size_t i : growing) grows[i] = 1;

    GaussianCloud out;
    out.shDegree = cloud.shDegree;
    out.background = cloud.background;
    // Survivors keep their place and optimiser state; a split parent is replaced by its halves.
    for (size_t i = 0; i < n; ++i) {
        if (!keep[i] || (grows[i] && largestScale(cloud, i) > splitAbove)) continue;
        append(out, cloud, i);
        result.sourceOf.push_back(int64_t(i));
    }
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (size_t i : growing) {
        if (largestScale(cloud, i) <= splitAbove) {
            append(out, cloud, i);  // the clone: an exact copy that the gradient moves away
            result.sourceOf.push_back(-1);
            ++result.cloned;
            continue;
        }
        // Two halves drawn from the parent's own distribution, each 1.6 times smaller.
        const Eigen::Quaternionf q(cloud.rotation[0][i], cloud.rotation[1][i], cloud.rotation[2][i],
                                   cloud.rotation[3][i]);
        const Eigen::Matrix3f r = q.normalized().toRotationMatrix();
        const Eigen::Vector3f s(std::exp(cloud.logScale[0][i]), std::exp(cloud.logScale[1][i]),
                                std::exp(cloud.logScale[2][i]));
        for (int half = 0; half < 2; ++half) {
            const Eigen::Vector3f local(s.x() * normal(random), s.y() * normal(random), s.z() * normal(random));
            append(out, cloud, i);
            const Eigen::Vector3f offset = r * local;
            const size_t j = out.size() - 1;
            for (int k = 0; k < 3; ++k) {
                out.mean[k][j] += offset(k);
                out.logScale[k][j] -= std::log(1.6f);
            }
            result.sourceOf.push_back(-1);
        }
        ++result.split;
    }
    cloud = std::move(out);
    return result;
}

void resetOpacity(GaussianCloud& cloud, double value) {
    const float ceiling = float(std::log(value / (1 - value)));
    for (float& logit : cloud.opacityLogit) logit = std::min(logit, ceiling);
}

size_t trainingBytesPerGaussian(int shDegree) {
    const size_t parameters = 3 + 3 + 4 + 1 + 3 * size_t(shCoefficients(shDegree));
    // Value, gradient and two moments per parameter; screen gradient, views and radius.
    return 4 * parameters * sizeof(float) + 2 * sizeof(float) + sizeof(uint32_t);
}

size_t gaussiansWithinBudget(size_t bytes, int shDegree) { return bytes / trainingBytesPerGaussian(shDegree); }

}  // namespace livgm::mapping::gaussians
