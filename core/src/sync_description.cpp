// SPDX-License-Identifier: MIT
#include "livgm/core/sync_description.hpp"

#include <set>

#include "livgm/core/config_map.hpp"

namespace livgm::core {
namespace {

unsigned lineKey(ConfigMap& map) { return static_cast<unsigned>(map.requiredInteger("line", 0, 1023)); }

}  // namespace

SyncDescription readSyncDescription(ConfigMap& map) {
    SyncDescription s;
    s.enabled = true;
    s.gpioChip = map.optionalString("gpio_chip", "");
    s.fakeLines = static_cast<unsigned>(map.optionalInteger("fake_lines", 1, 1024, s.fakeLines));
    std::set<unsigned> used;
    const auto claim = [&](ConfigMap& m, unsigned line) {
        if (!used.insert(line).second) m.fail("line", "GPIO line " + std::to_string(line) + " is used twice in sync:");
    };
    if (auto t = map.optionalMap("camera_trigger")) {
        s.cameraTrigger.enabled = true;
        s.cameraTrigger.line = lineKey(*t);
        claim(*t, s.cameraTrigger.line);
        const auto rate = t->optionalInteger("rate_hz", 1, 1000, 10);
        s.cameraTrigger.rateHz = static_cast<unsigned>(rate);
        s.cameraTrigger.widthNs = static_cast<int64_t>(t->optionalNumber("width_us", 1, 500'000, 1000) * 1000);
        if (s.cameraTrigger.widthNs >= 1'000'000'000 / rate) t->fail("width_us", "the pulse must be shorter than its period");
        t->finish();
    }
    if (auto p = map.optionalMap("pps")) {
        s.pps.enabled = true;
        s.pps.line = lineKey(*p);
        claim(*p, s.pps.line);
        s.pps.rateHz = 1;
        s.pps.widthNs = static_cast<int64_t>(p->optionalNumber("width_ms", 1, 900, 100) * 1e6);
        p->finish();
    }
    if (auto g = map.optionalMap("gprmc")) {
        s.gprmc.enabled = true;
        s.gprmc.port = g->requiredString("port");
        s.gprmc.baud = static_cast<unsigned>(g->optionalInteger("baud", 4800, 115200, 9600));
        s.gprmc.delayNs = static_cast<int64_t>(g->optionalNumber("delay_ms", 0, 800, 50) * 1e6);
        g->finish();
        if (!s.pps.enabled) map.fail("gprmc", "a GPRMC sentence names the second of a PPS edge: add `pps:` too");
    }
    for (auto& c : map.optionalMapList("capture")) {
        SyncDescription::Capture capture;
        capture.name = c.requiredString("name");
        capture.line = lineKey(c);
        claim(c, capture.line);
        capture.edges = c.optionalChoice("edges", {"rising", "falling", "both"}, "rising");
        if (c.has("fake_source")) capture.fakeSource = static_cast<unsigned>(c.requiredInteger("fake_source", 0, 1023));
        c.finish();
        s.captures.push_back(capture);
    }
    if (auto p = map.optionalMap("ptp")) {
        s.ptp.enabled = true;
        s.ptp.uds = p->optionalString("uds_address", s.ptp.uds);
        s.ptp.pmc = p->optionalString("pmc", s.ptp.pmc);
        s.ptp.offsetLimitNs = static_cast<int64_t>(p->optionalNumber("offset_limit_us", 0.1, 1e6, 100) * 1000);
        p->finish();
    }
    if (auto f = map.optionalMap("fake_faults")) {
        if (s.gpioChip != "fake") f->fail("fake_faults", "faults are injected into the fake chip's edges only (gpio_chip: fake)");
        if (!s.cameraTrigger.enabled) f->fail("fake_faults", "the faults are in the camera trigger's edges: add `camera_trigger:`");
        s.fakeFaults.lostEdges = f->optionalNumber("lost_edges", 0, 0.5, 0);
        s.fakeFaults.duplicatedEdges = f->optionalNumber("duplicated_edges", 0, 0.5, 0);
        s.fakeFaults.spuriousEdges = f->optionalNumber("spurious_edges", 0, 0.5, 0);
        s.fakeFaults.seed = static_cast<uint64_t>(f->optionalInteger("seed", 0, INT32_MAX, 1));
        f->finish();
    }
    s.cpu = static_cast<int>(map.optionalInteger("cpu", 0, 1023, -1));
    s.realtimePriority = static_cast<int>(map.optionalInteger("realtime_priority", 0, 99, s.realtimePriority));
    s.spinNs = map.optionalInteger("spin_us", 0, 5000, 500) * 1000;
    const bool needsChip = s.cameraTrigger.enabled || s.pps.enabled || !s.captures.empty();
    if (needsChip && s.gpioChip.empty()) {
        map.fail("gpio_chip", "the lines need a chip: /dev/gpiochip0 (gpiodetect lists them), or `fake` without GPIO");
    }
    for (const auto& c : s.captures) {
        if (c.fakeSource && s.gpioChip != "fake") map.fail("capture", c.name + ": fake_source needs gpio_chip: fake");
    }
    map.finish();
    return s;
}

}  // namespace livgm::core
