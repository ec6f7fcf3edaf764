// SPDX-License-Identifier: MIT
// Gaps, backward time and rate drops of one topic, judged against its own usual period: a
// 200 Hz IMU and a 1 Hz status topic each have their own idea of late.
#include <algorithm>

#include "livgm/recorder/log_summary.hpp"

namespace livgm::recorder {
namespace {

// A gap is this many usual periods without a message (two missing messages and a bit).
constexpr double kGapPeriods = 2.5;
// A rate drop is a window of at least this long with less than half the usual rate.
constexpr int64_t kMinWindowNs = 1'000'000'000;
constexpr size_t kMinMessages = 10;

void add(TopicSummary& t, TopicSummary::Anomaly a) {
    if (t.anomalies.size() < kMaxAnomalies) {
        t.anomalies.push_back(a);
    } else {
        ++t.moreAnomalies;
    }
}

}  // namespace

void findAnomalies(const std::vector<int64_t>& stamps, TopicSummary& t) {
    if (stamps.size() < kMinMessages) return;
    std::vector<int64_t> periods;
    for (size_t i = 1; i < stamps.size(); ++i) {
        if (stamps[i] > stamps[i - 1]) periods.push_back(stamps[i] - stamps[i - 1]);
    }
    if (periods.size() < kMinMessages / 2) return;
    std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
    const int64_t period = periods[periods.size() / 2];
    t.usualPeriodNs = period;

    std::vector<TopicSummary::Anomaly> found;
    using Kind = TopicSummary::Anomaly::Kind;
    for (size_t i = 1; i < stamps.size(); ++i) {
        const int64_t step = stamps[i] - stamps[i - 1];
        if (step < 0) found.push_back({Kind::TimeBackwards, stamps[i - 1], stamps[i], 0});
        if (step > kGapPeriods * period) found.push_back({Kind::Gap, stamps[i - 1], stamps[i], 0});
    }

    // Rate drops, in windows of at least a second or ten periods. Only windows without a gap
    // count: a gap is already reported as one.
    const int64_t window = std::max<int64_t>(kMinWindowNs, 10 * period);
    std::vector<int64_t> sorted = stamps;
    std::sort(sorted.begin(), sorted.end());
    const double usualRate = 1e9 / static_cast<double>(period);
    size_t first = 0;
    bool inDrop = false;
    TopicSummary::Anomaly drop{Kind::RateDrop, 0, 0, 0};
    uint64_t dropMessages = 0;
    const auto closeDrop = [&] {
        drop.rateHz = static_cast<double>(dropMessages) * 1e9 /
                      static_cast<double>(drop.endNs - drop.startNs);
        found.push_back(drop);
        inDrop = false;
    };
    for (int64_t start = sorted.front(); start + window <= sorted.back(); start += window) {
        while (first < sorted.size() && sorted[first] < start) ++first;
        // Empty windows lie inside a gap (reported already): skip them, so a clock that jumps
        // by years costs nothing.
        if (sorted[first] >= start + window) {
            start += (sorted[first] - start) / window * window;
            if (inDrop) closeDrop();
        }
        size_t last = first;
        int64_t largestStep = 0;
        while (last < sorted.size() && sorted[last] < start + window) {
            if (last > first) largestStep = std::max(largestStep, sorted[last] - sorted[last - 1]);
            ++last;
        }
        const double rate = static_cast<double>(last - first) * 1e9 / static_cast<double>(window);
        const bool low = rate < 0.5 * usualRate && largestStep <= kGapPeriods * period;
        if (low && !inDrop) drop.startNs = start, dropMessages = 0, inDrop = true;
        if (low) drop.endNs = start + window, dropMessages += last - first;
        if (inDrop && (!low || start + 2 * window > sorted.back())) closeDrop();
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& a, const auto& b) { return a.startNs < b.startNs; });
    for (const auto& a : found) add(t, a);
}

}  // namespace livgm::recorder
