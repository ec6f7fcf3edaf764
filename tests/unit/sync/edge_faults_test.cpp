// SPDX-License-Identifier: MIT
// The faults the simulated rig puts into the camera trigger's edge records: each kind at about
// its rate, where the rig-file comment says, numbered as a real line's records would be, and the
// same for the same seed.
#include <gtest/gtest.h>

#include <set>

#include "livgm/sync/edge_faults.hpp"

namespace livgm::sync {
namespace {

constexpr int64_t kPeriod = 100'000'000;
constexpr int64_t kStart = 1'797'000'000'000'000'000;

core::TriggerEvent planned(uint32_t sequence) {
    core::TriggerEvent e;
    e.line = "camera_trigger";
    e.generated = true;
    e.sequence = sequence;
    e.rawTimeNs = kStart + sequence * kPeriod;
    e.header.stamp = core::Stamp::fromNanoseconds(e.rawTimeNs + 2'000);  // measured 2 us late
    return e;
}

std::vector<core::TriggerEvent> run(const core::SyncDescription::FakeFaults& rates, int edges) {
    EdgeFaults faults(rates, kPeriod);
    std::vector<core::TriggerEvent> out;
    for (int n = 1; n <= edges; ++n) {
        for (auto& e : faults.apply(planned(n))) out.push_back(e);
    }
    return out;
}

TEST(EdgeFaults, EachFaultComesAtItsRateWhereTheRigFileSays) {
    core::SyncDescription::FakeFaults rates{0.03, 0.04, 0.05, 7};
    constexpr int kEdges = 10'000;
    EdgeFaults faults(rates, kPeriod);
    std::set<int64_t> plannedSeen;
    size_t lost = 0, duplicated = 0, spurious = 0;
    uint32_t lastSequence = 0;
    for (int n = 1; n <= kEdges; ++n) {
        const auto edge = planned(n);
        const auto out = faults.apply(edge);
        bool real = false;
        for (const auto& e : out) {
            EXPECT_GT(e.sequence, lastSequence);  // in order, never reused
            lastSequence = e.sequence;
            if (e.rawTimeNs != edge.rawTimeNs) {
                // Spurious: between the previous edge and this one, 20-80 % of a period before it.
                ++spurious;
                const int64_t before = edge.header.stamp.nanoseconds() - e.header.stamp.nanoseconds();
                EXPECT_GE(before, kPeriod / 5);
                EXPECT_LE(before, kPeriod * 4 / 5);
                EXPECT_EQ(e.rawTimeNs, e.header.stamp.nanoseconds());
                EXPECT_FALSE(real) << "a spurious edge comes before the real one";
            } else if (!real) {
                real = true;
                EXPECT_EQ(e.header.stamp, edge.header.stamp);
            } else {
                ++duplicated;  // the planned time again, 30 us after the real edge
                EXPECT_EQ(e.header.stamp.nanoseconds(), edge.header.stamp.nanoseconds() + 30'000);
            }
        }
        lost += !real;
    }
    const auto c = faults.counts();
    EXPECT_EQ(c.lost, lost);
    EXPECT_EQ(c.duplicated, duplicated);
    EXPECT_EQ(c.spurious, spurious);
    // Within 25 % of the expected counts (3 sigma is about 17 % for the rarest).
    EXPECT_NEAR(static_cast<double>(lost), 0.03 * kEdges, 0.25 * 0.03 * kEdges);
    EXPECT_NEAR(static_cast<double>(duplicated), 0.04 * 0.97 * kEdges, 0.25 * 0.04 * kEdges);
    EXPECT_NEAR(static_cast<double>(spurious), 0.05 * kEdges, 0.25 * 0.05 * kEdges);
    // Every record takes a number, and only a lost one leaves a gap.
    EXPECT_EQ(lastSequence, kEdges + duplicated + spurious);
}

TEST(EdgeFaults, NoRatesChangeNothingAndASeedRepeats) {
    const auto clean = run({}, 500);
    ASSERT_EQ(clean.size(), 500u);
    for (size_t i = 0; i < clean.size(); ++i) {
        EXPECT_EQ(clean[i].sequence, i + 1);
        EXPECT_EQ(clean[i].header.stamp, planned(static_cast<uint32_t>(i + 1)).header.stamp);
    }
    const core::SyncDescription::FakeFaults rates{0.05, 0.05, 0.05, 3};
    const auto a = run(rates, 500), b = run(rates, 500);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].sequence, b[i].sequence);
        EXPECT_EQ(a[i].header.stamp, b[i].header.stamp);
    }
    auto other = rates;
    other.seed = 4;
    const auto c = run(other, 500);
    bool differs = c.size() != a.size();
    for (size_t i = 0; !differs && i < a.size(); ++i) differs = c[i].header.stamp != a[i].header.stamp;
    EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace livgm::sync
