// SPDX-License-Identifier: MIT
// livgm report SESSION: SESSION/report.html, one self-contained page about a session for a
// person to look at: devices, rates, drops, gaps and faults over time, the trajectory beside
// the ground truth and its error, the LIO's time per scan. The page draws itself from the data
// embedded in it; nothing is fetched.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/mapping/eval/trajectory_error.hpp"
#include "livgm/mapping/log/session_reader.hpp"
#include "livgm/recorder/log_summary.hpp"
#include "log_summary_json.hpp"
#include "report_page.hpp"
#include "text_output.hpp"

namespace livgm::apps {
namespace {

namespace fs = std::filesystem;

std::optional<std::string> readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= uint8_t(bytes[i + 2]);
        out += digits[(v >> 18) & 63], out += digits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[v & 63] : '=';
    }
    return out;
}

// The map's images (map/renders/*.png) as data URIs, so the page needs no other file.
void imagesField(core::JsonWriter& j, const std::string& dir) {
    j.key("images").beginObject();
    std::error_code ec;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir + "/map/renders", ec))
        if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    for (const auto& name : names) {
        if (const auto bytes = readText(dir + "/map/renders/" + name))
            j.field("renders/" + name, "data:image/png;base64," + base64(*bytes));
    }
    j.endObject();
}

// [t (s since t0), x, y] every `stride` poses, optionally moved by `alignment`.
void positions(core::JsonWriter& j, const mapping::Trajectory& poses, int64_t t0, size_t stride,
               const Eigen::Isometry3d& alignment) {
    j.beginArray();
    for (size_t i = 0; i < poses.size(); i += stride) {
        const Eigen::Vector3d p = alignment * poses[i].pose.translation();
        j.beginArray().value((poses[i].stampNs - t0) * 1e-9).value(p.x()).value(p.y()).endArray();
    }
    j.endArray();
}

// The LIO's trajectory, and beside it the ground truth and the error over time when there is
// one. Null when the session was never mapped.
void trajectoryField(core::JsonWriter& j, const std::string& dir, int64_t t0) {
    j.key("trajectory");
    const std::string estimatePath = dir + "/map/trajectory.tum", gtPath = dir + "/gt/trajectory.tum";
    if (!fs::exists(estimatePath)) {
        j.null();
        return;
    }
    auto estimate = mapping::readTumTrajectory(estimatePath);
    j.beginObject();
    if (!estimate.isOk()) {
        j.field("error", estimate.status().message()).key("estimate").beginArray().endArray();
        j.endObject();
        return;
    }
    std::optional<mapping::Trajectory> gt;
    std::optional<mapping::TrajectoryErrors> errors;
    if (fs::exists(gtPath)) {
        auto read = mapping::readTumTrajectory(gtPath);
        if (!read.isOk()) {
            j.field("error", "ground truth: " + read.status().message());
        } else {
            gt = std::move(read).value();
            auto compared = mapping::compareTrajectories(*gt, estimate.value());
            if (compared.isOk()) errors = std::move(compared).value();
            else j.field("error", "ground truth: " + compared.status().message());
        }
    }
    const Eigen::Isometry3d alignment =
        errors ? errors->alignment : Eigen::Isometry3d::Identity();
    j.key("estimate");
    positions(j, estimate.value(), t0, 1, alignment);
    j.key("gt");
    if (gt) positions(j, *gt, t0, std::max<size_t>(1, gt->size() / 4000), Eigen::Isometry3d::Identity());
    else j.null();
    j.key("errors");
    if (errors) {
        j.beginArray();
        for (const auto& [stamp, e] : errors->alignedErrors)
            j.beginArray().value((stamp - t0) * 1e-9).value(e).endArray();
        j.endArray();
        j.field("ate_rmse_m", errors->ateRmseM)
            .field("ate_max_m", errors->ateMaxM)
            .field("path_m", errors->pathLengthM);
    } else {
        j.null();
    }
    j.endObject();
}

int report(const std::string& dir, const std::string& outPath) {
    if (!fs::is_directory(dir)) {
        std::cerr << "livgm report: " << dir << " is not a folder: pass a session folder\n";
        return 2;
    }
    // A session without logs (a recording that never wrote one) still gets its page.
    auto found = mapping::sessionLogFiles(dir);
    const std::vector<std::string> logs = found.isOk() ? std::move(found).value() : std::vector<std::string>{};
    if (logs.empty() && !fs::exists(dir + "/session.json")) {
        std::cerr << "livgm report: " << dir
                  << " holds neither session.json nor log_NNN.mcap: pass a session folder made "
                     "by livgm record, replay or sim world\n";
        return 2;
    }
    std::vector<recorder::LogSummary> summaries;
    int64_t t0 = INT64_MAX;
    for (const auto& path : logs) {
        summaries.push_back(recorder::summarizeLog(path));
        for (const auto& t : summaries.back().topics)
            if (t.messages) t0 = std::min(t0, t.firstStampNs);
    }
    if (t0 == INT64_MAX) t0 = 0;

    core::JsonWriter j;
    j.beginObject();
    j.field("session", fs::path(dir).filename().empty() ? fs::path(dir).parent_path().filename().string()
                                                       : fs::path(dir).filename().string());
    j.field("t0_ns", t0);
    // Files we read as they are: the page parses them, so a damaged one is reported there.
    j.key("files").beginObject();
    // The page names each by its file name; the offline map's (livgm demo trains one into
    // map_offline/ beside the live one) by its own.
    for (const auto& [name, key] : std::vector<std::pair<std::string, std::string>>{
             {"session.json", "session.json"},
             {"map/lio_stats.json", "lio_stats.json"},
             {"map/train_stats.json", "train_stats.json"},
             {"map_offline/train_stats.json", "offline_train_stats.json"}}) {
        const auto text = readText(dir + "/" + name);
        j.key(key);
        if (text) j.value(*text);
        else j.null();
    }
    j.endObject();
    j.key("logs").beginArray();
    for (const auto& s : summaries) j.raw(logSummaryJson(s));
    j.endArray();
    trajectoryField(j, dir, t0);
    imagesField(j, dir);
    j.key("sync").null();  // no sync service yet
    j.endObject();

    const std::string out = outPath.empty() ? dir + "/report.html" : outPath;
    if (auto s = writeTextAtomically(out, pageWithData(reportPageTemplate(), "/*LIVGM_REPORT_DATA*/", j.str()));
        !s.isOk()) {
        std::cerr << "livgm report: " << s.message() << "\n";
        return 1;
    }
    for (const auto& s : summaries) {
        if (s.scan.health != recorder::FileHealth::Complete)
            spdlog::warn("{}: {} ({})", s.path, recorder::toString(s.scan.health), s.scan.detail);
    }
    std::cout << out << "\n";
    return 0;
}

}  // namespace

Command addReportCommand(CLI::App& app) {
    auto dir = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    app.add_option("session", *dir, "A session folder")->required();
    app.add_option("--out", *out, "Where to write the page (default SESSION/report.html)");
    app.footer(
        "One self-contained HTML file (no network): session health, devices, topic rates, "
        "gaps and device events over time, the trajectory from above beside the ground truth "
        "and its error, the LIO's time per scan. Open it in any browser.");
    return [dir, out] { return report(*dir, *out); };
}

}  // namespace livgm::apps
