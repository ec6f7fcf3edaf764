// SPDX-License-Identifier: MIT
// livgm log info: per-topic counts, rates, stamps, gaps and bytes of a log, and its health.
#include <cstdio>
#include <ctime>
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "sync_status_text.hpp"
#include "livgm/recorder/log_summary.hpp"
#include "log_summary_json.hpp"

namespace livgm::apps {
namespace {

std::string utc(int64_t ns) {
    const time_t s = static_cast<time_t>(ns / 1'000'000'000);
    tm t{};
    gmtime_r(&s, &t);
    char text[40];
    const size_t n = std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S", &t);
    std::snprintf(text + n, sizeof(text) - n, ".%03d", static_cast<int>(ns / 1'000'000 % 1000));
    return text;
}

std::string humanBytes(uint64_t bytes) {
    char text[32];
    if (bytes >= 1u << 20)
        std::snprintf(text, sizeof(text), "%.1f MiB", bytes / 1048576.0);
    else if (bytes >= 1u << 10)
        std::snprintf(text, sizeof(text), "%.1f KiB", bytes / 1024.0);
    else
        std::snprintf(text, sizeof(text), "%llu B", static_cast<unsigned long long>(bytes));
    return text;
}

// What the user should do about a damaged file.
std::string advice(recorder::FileHealth health) {
    switch (health) {
        case recorder::FileHealth::Truncated:
            return "the data above was read up to the cut; copy the file before anything else "
                   "writes to the disk";
        case recorder::FileHealth::Corrupt:
            return "the data above was read up to the damage; the rest of the file is not trusted";
        case recorder::FileHealth::NotMcap:
            return "pass a log_NNN.mcap file from a session folder";
        default:
            return "";
    }
}

std::string anomalyText(const recorder::TopicSummary& t, const recorder::TopicSummary::Anomaly& a) {
    using Kind = recorder::TopicSummary::Anomaly::Kind;
    char text[160];
    const double ms = (a.endNs - a.startNs) * 1e-6;
    if (a.kind == Kind::Gap) {
        std::snprintf(text, sizeof(text), "gap of %.0f ms (about %.0f messages missing)", ms,
                      (a.endNs - a.startNs) / static_cast<double>(t.usualPeriodNs) - 1);
    } else if (a.kind == Kind::TimeBackwards) {
        std::snprintf(text, sizeof(text), "TIME WENT BACKWARDS by %.3f ms", -ms);
    } else {
        std::snprintf(text, sizeof(text), "rate dropped to %.1f Hz (usually %.1f Hz) for %.1f s",
                      a.rateHz, 1e9 / t.usualPeriodNs, ms * 1e-3);
    }
    return text;
}

// The record the recorder leaves at the end of each file: what it had dropped by then.
void printDrops(const recorder::LogSummary& s) {
    if (!s.hasDropRecord) {
        if (s.scan.health != recorder::FileHealth::Complete) {
            std::printf("drops: unknown (the recorder did not close this file)\n");
        }
        return;
    }
    std::string list;
    uint64_t total = 0;
    for (const auto& [key, value] : s.drops) {
        const uint64_t n = std::stoull(value);
        total += n;
        if (n > 0) list += "  " + key + " " + value;
    }
    std::printf("drops recorded by the recorder (session totals when this file closed): %s\n",
                total == 0 ? "none" : list.c_str() + 2);
}

void printSync(const recorder::SyncHealth& sync) {
    if (!sync.present) return;
    std::string edges;
    for (const auto& [line, n] : sync.risingEdges) edges += fmt::format("{}{} {}", edges.empty() ? "" : ", ", line, n);
    std::printf("sync: %s\n", edges.empty() ? "no edges" : (edges + " rising edges").c_str());
    if (sync.framesMatched + sync.framesUnmatched) {
        std::printf("  camera frames on their trigger edge: %llu, with a fallback stamp: %llu\n",
                    static_cast<unsigned long long>(sync.framesMatched),
                    static_cast<unsigned long long>(sync.framesUnmatched));
    }
    if (sync.hasStatus) std::printf("  last status: %s\n", syncStatusLine(sync.last).c_str());
    for (const auto& e : sync.events) std::printf("  %s  %s\n", utc(e.stampNs).c_str(), e.what.c_str());
}

void printText(const recorder::LogSummary& s) {
    const auto& scan = s.scan;
    std::printf("%s: %s, %s", s.path.c_str(), humanBytes(scan.fileSize).c_str(),
                toString(scan.health));
    if (!scan.profile.empty())
        std::printf(", profile %s, written by %s", scan.profile.c_str(), scan.library.c_str());
    std::printf("\n%-28s %-30s %8s %9s %-23s %-23s %11s %10s\n", "topic", "type", "messages",
                "rate Hz", "first stamp (UTC)", "last stamp (UTC)", "largest gap", "bytes");
    for (const auto& t : s.topics) {
        char gap[24];
        std::snprintf(gap, sizeof(gap), "%.3f s", t.largestGapNs * 1e-9);
        std::printf("%-28s %-30s %8llu %9.2f %-23s %-23s %11s %10s\n", t.topic.c_str(),
                    t.schema.c_str(), static_cast<unsigned long long>(t.messages), t.rateHz(),
                    t.messages ? utc(t.firstStampNs).c_str() : "-",
                    t.messages ? utc(t.lastStampNs).c_str() : "-", gap,
                    humanBytes(t.bytes).c_str());
    }
    for (const auto& t : s.topics) {
        for (const auto& a : t.anomalies) {
            std::printf("%s  %s  %s\n", t.topic.c_str(), utc(a.startNs).c_str(),
                        anomalyText(t, a).c_str());
        }
        if (t.moreAnomalies) {
            std::printf("%s  ... and %llu more\n", t.topic.c_str(),
                        static_cast<unsigned long long>(t.moreAnomalies));
        }
    }
    printDrops(s);
    for (const auto& d : s.devices) {
        if (d.events.empty()) continue;  // its status messages were lost with the damage
        if (d.kind == "imu") {
            std::printf("IMU %s on %s: lost %llu times, %llu samples dropped incomplete, %llu malformed frames\n",
                        d.device.c_str(), d.topic.c_str(), static_cast<unsigned long long>(d.reconnects),
                        static_cast<unsigned long long>(d.lostPackets),
                        static_cast<unsigned long long>(d.malformedDatagrams));
        } else if (d.kind == "camera") {
            std::printf(
                "camera %s on %s: %llu reconnects, %llu failed and %llu malformed frames, "
                "%llu missing packets\n",
                d.device.c_str(), d.topic.c_str(), static_cast<unsigned long long>(d.reconnects),
                static_cast<unsigned long long>(d.failedFrames),
                static_cast<unsigned long long>(d.malformedDatagrams),
                static_cast<unsigned long long>(d.lostPackets));
        } else {
            std::printf(
                "device %s on %s: %llu reconnects, %llu lost packets, %llu malformed and %llu "
                "stranger "
                "datagrams\n",
                d.device.c_str(), d.topic.c_str(), static_cast<unsigned long long>(d.reconnects),
                static_cast<unsigned long long>(d.lostPackets),
                static_cast<unsigned long long>(d.malformedDatagrams),
                static_cast<unsigned long long>(d.strangerDatagrams));
        }
        for (const auto& e : d.events)
            std::printf("  %s  %s\n", utc(e.stampNs).c_str(), e.what.c_str());
    }
    printSync(s.sync);
    std::printf("%llu messages in %llu chunks\n",
                static_cast<unsigned long long>(scan.messageCount),
                static_cast<unsigned long long>(scan.chunkCount));
    std::printf("health: %s", toString(scan.health));
    if (!scan.detail.empty()) std::printf(": %s", scan.detail.c_str());
    std::printf("\n");
    if (!s.statisticsMismatch.empty())
        std::printf("summary mismatch: %s\n", s.statisticsMismatch.c_str());
    if (const auto a = advice(scan.health); !a.empty()) std::printf("what to do: %s\n", a.c_str());
}

}  // namespace

Command addLogInfoCommand(CLI::App& app) {
    struct Options {
        std::string file;
        bool json = false;
    };
    auto options = std::make_shared<Options>();
    app.add_option("file", options->file, "The MCAP log (a session's log_NNN.mcap)")->required();
    app.add_flag("--json", options->json, "Print the summary as JSON");
    app.footer(
        "Exit code: 0 complete, 1 truncated or corrupt (what could be read is reported), "
        "2 not an MCAP file or not readable.");
    return [options] {
        const auto summary = recorder::summarizeLog(options->file);
        if (options->json)
            std::cout << logSummaryJson(summary);
        else
            printText(summary);
        if (summary.scan.health == recorder::FileHealth::NotMcap) {
            std::cerr << "livgm log info: " << options->file << ": " << summary.scan.detail << "\n";
            return 2;
        }
        const bool healthy = summary.scan.health == recorder::FileHealth::Complete &&
                             summary.statisticsMismatch.empty();
        return healthy ? 0 : 1;
    };
}

}  // namespace livgm::apps
