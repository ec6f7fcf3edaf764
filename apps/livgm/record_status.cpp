// SPDX-License-Identifier: MIT
#include "record_status.hpp"

#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>

namespace livgm::apps {
namespace {

std::string formatted(const char* format, double value) {
    char text[32];
    std::snprintf(text, sizeof(text), format, value);
    return text;
}

std::string bytesText(uint64_t bytes) {
    if (bytes >= 10'000'000'000ull) return formatted("%.0f GB", bytes / 1e9);
    if (bytes >= 1'000'000'000ull) return formatted("%.1f GB", bytes / 1e9);
    return formatted("%.0f MB", bytes / 1e6);
}

std::string elapsedText(std::chrono::steady_clock::duration elapsed) {
    const long s =
        static_cast<long>(std::chrono::duration_cast<std::chrono::seconds>(elapsed).count());
    char text[32];
    std::snprintf(text, sizeof(text), "%02ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    return text;
}

size_t terminalWidth() {
    winsize w{};
    return ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0 ? w.ws_col : 120;
}

}  // namespace

RecordStatus::RecordStatus(bool onTerminal, core::Duration logEvery)
    : onTerminal_(onTerminal), logEvery_(logEvery) {}

std::string RecordStatus::update(const recorder::RecorderCounters& recorder,
                                 const std::vector<core::SubscriberCounters>& bus) {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - lastSample_).count();
    lastSample_ = now;

    std::string line = elapsedText(now - start_);
    for (const auto& [topic, counters] : recorder.topics) {
        const uint64_t before = lastCounts_[topic];
        lastCounts_[topic] = counters.messages;
        const double rate = seconds > 0 ? (counters.messages - before) / seconds : 0;
        line += "  " + topic + formatted(rate >= 100 ? " %.0f/s" : " %.1f/s", rate);
    }
    uint64_t drops = 0;
    std::map<std::string, uint64_t> byTopic;
    for (const auto& s : bus) {
        drops += s.dropped;
        for (const auto& [topic, n] : s.droppedByTopic) byTopic[topic] += n;
    }
    line += "  drops " + std::to_string(drops + recorder.messagesLost);
    if (!byTopic.empty()) {
        std::string detail;
        for (const auto& [topic, n] : byTopic) {
            detail += (detail.empty() ? "" : ", ") + topic + " " + std::to_string(n);
        }
        line += " (" + detail + ")";
    }
    line += "  disk " + bytesText(recorder.freeBytes) + " left";
    if (!recorder.files.empty()) {
        line += "  " + recorder.files.back() + ", " + bytesText(recorder.fileBytes) + " in all";
    }
    line_ = line;
    return line_;
}

void RecordStatus::show() {
    if (onTerminal_) {
        // \r and erase-to-end redraw the line in place; cut it to the terminal so it never wraps.
        const std::string shown = line_.substr(0, terminalWidth() - 1);
        std::fprintf(stderr, "\r\033[K%s", shown.c_str());
        std::fflush(stderr);
        drawn_ = true;
        return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - lastLog_ < logEvery_) return;
    lastLog_ = now;
    spdlog::info("status: {}", line_);
}

void RecordStatus::finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
}

}  // namespace livgm::apps
