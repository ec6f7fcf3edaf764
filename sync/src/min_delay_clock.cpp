// SPDX-License-Identifier: MIT
#include "livgm/sync/min_delay_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace livgm::sync {
namespace {

constexpr size_t kDriftWindows = 5;
constexpr double kLargestDrift = 500e-6;  // 500 ppm: ten times a poor crystal's

int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

struct Line {
    double offsetNs = 0;  // at x = 0 (the newest window)
    double slope = 0;     // ns of offset per ns of device time
    double sigmaNs = -1;  // of the offset at x = 0; -1 while fewer than three points
};

// Least squares through (x, y), x relative to the newest point.
Line fitLine(const std::vector<double>& x, const std::vector<double>& y) {
    const size_t n = x.size();
    Line line;
    if (n == 0) return line;
    if (n == 1) return {y[0], 0, -1};
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
    mx /= n, my /= n;
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
    line.slope = sxx > 0 ? sxy / sxx : 0;
    line.offsetNs = my - line.slope * mx;
    if (n >= 3 && sxx > 0) {
        double ss = 0;
        for (size_t i = 0; i < n; ++i) {
            const double r = y[i] - (line.offsetNs + line.slope * x[i]);
            ss += r * r;
        }
        const double s = std::sqrt(ss / (n - 2));
        line.sigmaNs = s * std::sqrt(1.0 / n + mx * mx / sxx);
    }
    return line;
}

// The slope of the line under every point that runs closest to them (Moon, Skelly and Towsley,
// "Estimation and removal of clock skew from network delay measurements", INFOCOM 1999): the
// edge of the points' lower convex hull above their mean x. A delay only ever adds, so the
// points that sit higher than the line (a busier second) do not tilt it, as they tilt a least
// squares line. x ascending.
double lowerEnvelopeSlope(const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<size_t> hull;
    for (size_t i = 0; i < x.size(); ++i) {
        // Pop while the last hull point lies on or above the chord from the one before to i.
        while (hull.size() >= 2) {
            const size_t a = hull[hull.size() - 2], b = hull.back();
            const double cross = (x[b] - x[a]) * (y[i] - y[a]) - (y[b] - y[a]) * (x[i] - x[a]);
            if (cross > 0) break;
            hull.pop_back();
        }
        hull.push_back(i);
    }
    if (hull.size() < 2) return 0;
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    for (size_t k = 1; k < hull.size(); ++k) {
        const size_t a = hull[k - 1], b = hull[k];
        if (x[b] >= mean || k + 1 == hull.size()) return (y[b] - y[a]) / (x[b] - x[a]);
    }
    return 0;
}

}  // namespace

void MinDelayClock::observe(int64_t deviceNs, core::Stamp host) {
    std::lock_guard lock(mutex_);
    // A device clock that runs backwards by more than a second restarted.
    if (pairs_ > 0 && deviceNs + 1'000'000'000 < lastDeviceNs_) clearLocked(), ++resets_;
    lastDeviceNs_ = deviceNs;
    ++pairs_;
    const int64_t offset = host.nanoseconds() - deviceNs;
    const int64_t index = floorDiv(deviceNs, options_.windowNs);
    // The line goes through closed windows only: a window just opened holds a pair or two whose
    // delay is anything, and a line through it would move every stamp by that delay. Until the
    // first window closes, the best pair so far is the offset.
    if (windows_.empty() || windows_.back().index < index) {
        if (!windows_.empty()) closeWindow(windows_.back());
        windows_.push_back({index, deviceNs, offset, false});
        while (windows_.size() > options_.windows + 1) windows_.pop_front();
        refit();
    } else if (windows_.back().index == index && offset < windows_.back().offsetNs) {
        windows_.back().deviceNs = deviceNs, windows_.back().offsetNs = offset;
        if (windows_.size() == 1) refit();
    }
    // A pair in an older window than the newest (out of order) adds nothing the fit needs.
}

void MinDelayClock::closeWindow(Window& w) {
    const size_t closed = windows_.size() - 1;  // before this one
    if (!fit_.valid || closed < 3) return;
    const double predicted = static_cast<double>(fit_.offsetNs) +
                             static_cast<double>(w.deviceNs - fit_.referenceDeviceNs) * fit_.driftPpm * 1e-6;
    const double limit = std::max(static_cast<double>(options_.outlierFloorNs), 5 * residualNs_);
    w.rejected = std::abs(static_cast<double>(w.offsetNs) - predicted) > limit;
    farRun_ = w.rejected ? farRun_ + 1 : 0;
    if (farRun_ >= 3) {
        // The device clock stepped: what came before describes a clock that is gone.
        while (windows_.size() > 3) windows_.pop_front();
        for (auto& kept : windows_) kept.rejected = false;
        farRun_ = 0;
        ++resets_;
    }
}

void MinDelayClock::refit() {
    // The windows the line goes through: the closed ones that fit, or the open one while it is
    // alone.
    const size_t n = windows_.size() == 1 ? 1 : windows_.size() - 1;
    std::vector<const Window*> kept;
    for (size_t i = 0; i < n; ++i)
        if (!windows_[i].rejected) kept.push_back(&windows_[i]);
    if (kept.empty()) kept.push_back(&windows_[n - 1]);
    const Window& newest = *kept.back();
    std::vector<double> x, y;
    for (const Window* w : kept) {
        x.push_back(static_cast<double>(w->deviceNs - newest.deviceNs));
        y.push_back(static_cast<double>(w->offsetNs - newest.offsetNs));
    }
    // Least squares for the scatter (the uncertainty, the outlier limit); the lower envelope for
    // the drift.
    Line line = fitLine(x, y);
    double ss = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        const double r = y[i] - (line.offsetNs + line.slope * x[i]);
        ss += r * r;
    }
    residualNs_ = std::sqrt(ss / static_cast<double>(x.size()));
    // A drift needs a few seconds to be told from the windows' scatter; until then, and for a
    // slope no quartz clock has, the clocks are taken to run together.
    const double span = x.empty() ? 0 : -x.front();
    line.slope = lowerEnvelopeSlope(x, y);
    if (x.size() < kDriftWindows || span < 4e9 || std::abs(line.slope) > kLargestDrift) line.slope = 0;
    // Every pair was late, never early: the line goes under all of them (the lower envelope),
    // not through their middle, so no stamp it gives is later than that pair's arrival.
    double lowest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < x.size(); ++i) lowest = std::min(lowest, y[i] - line.slope * x[i]);
    line.offsetNs = lowest;
    fit_.valid = true;
    fit_.referenceDeviceNs = newest.deviceNs;
    fit_.offsetNs = newest.offsetNs + std::llround(line.offsetNs);
    fit_.driftPpm = line.slope * 1e6;
    fit_.uncertaintyNs = line.sigmaNs;
    fit_.outliers = static_cast<uint64_t>(
        std::count_if(windows_.begin(), windows_.end(), [](const Window& w) { return w.rejected; }));
}

std::optional<core::Stamp> MinDelayClock::toRig(int64_t deviceNs) const {
    std::lock_guard lock(mutex_);
    if (!fit_.valid) return std::nullopt;
    const double drift = static_cast<double>(deviceNs - fit_.referenceDeviceNs) * fit_.driftPpm * 1e-6;
    return core::Stamp::fromNanoseconds(deviceNs + fit_.offsetNs + std::llround(drift));
}

void MinDelayClock::reset() {
    std::lock_guard lock(mutex_);
    clearLocked();
    ++resets_;
}

void MinDelayClock::clearLocked() {
    windows_.clear();
    fit_ = {};
    residualNs_ = 0;
    farRun_ = 0;
}

core::ClockEstimate MinDelayClock::estimate() const {
    std::lock_guard lock(mutex_);
    core::ClockEstimate e = fit_;
    e.pairs = pairs_;
    e.resets = resets_;
    return e;
}

}  // namespace livgm::sync
