// SPDX-License-Identifier: MIT
// livgm: the one binary of the rig stack, with a subcommand per job.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "livgm/core/memory_policy.hpp"
#include "livgm/version.hpp"

int main(int argc, char** argv) {
    livgm::core::keepLargeBuffersInHeap();
    CLI::App app{"livgm " LIVGM_VERSION
                 " - host software of the LIV-GaussMap handheld LiDAR-inertial-visual rig"};
    app.set_version_flag("--version", LIVGM_VERSION);
    app.require_subcommand(1);

    std::map<CLI::App*, livgm::apps::Command> commands;
    auto* record = app.add_subcommand("record", "Record a session of a rig into MCAP logs");
    commands[record] = livgm::apps::addRecordCommand(*record);
    auto* replay = app.add_subcommand(
        "replay", "Play a recorded session onto the bus in place of the devices, into a new session");
    commands[replay] = livgm::apps::addReplayCommand(*replay);
    auto* report = app.add_subcommand("report", "Write SESSION/report.html: one page about a session");
    commands[report] = livgm::apps::addReportCommand(*report);
    auto* trainCmd = app.add_subcommand("train", "Train a Gaussian map on a mapped session's camera frames");
    commands[trainCmd] = livgm::apps::addTrainCommand(*trainCmd);
    auto* demo = app.add_subcommand(
        "demo", "The whole chain on the simulated rig: record with the live LIO, map, evaluate, report");
    commands[demo] = livgm::apps::addDemoCommand(*demo);
    auto* log = app.add_subcommand("log", "Inspect recorded logs");
    log->require_subcommand(1);
    auto* info = log->add_subcommand("info", "Summarise an MCAP log: topics, rates, gaps, health");
    commands[info] = livgm::apps::addLogInfoCommand(*info);
    auto* recover =
        log->add_subcommand("recover", "Rewrite a damaged log as a valid, indexed MCAP");
    commands[recover] = livgm::apps::addLogRecoverCommand(*recover);

    auto* sim = app.add_subcommand("sim", "Simulated devices and worlds");
    sim->require_subcommand(1);
    auto* avia = sim->add_subcommand("avia", "Run a simulated Livox Avia (Livox SDK 1 over UDP)");
    commands[avia] = livgm::apps::addSimAviaCommand(*avia);
    auto* camera = sim->add_subcommand(
        "camera", "Run a simulated MV-CA013 camera (GigE Vision, the synthetic world's images)");
    commands[camera] = livgm::apps::addSimCameraCommand(*camera);
    auto* world = sim->add_subcommand(
        "world", "Generate a session of a rig in the synthetic world, with ground truth");
    commands[world] = livgm::apps::addSimWorldCommand(*world);
    auto* exportCommand = sim->add_subcommand(
        "export", "Write a session in open formats: scans, IMU CSV, PNG images, poses");
    commands[exportCommand] = livgm::apps::addSimExportCommand(*exportCommand);
    auto* simRender = sim->add_subcommand(
        "render", "The simulated camera's images at any rig poses of a session's world (the truth for novel views)");
    commands[simRender] = livgm::apps::addSimRenderCommand(*simRender);

    auto* lio =
        app.add_subcommand("lio", "LiDAR-inertial odometry over a session: trajectory, planes");
    commands[lio] = livgm::apps::addLioCommand(*lio);
    auto* eval = app.add_subcommand("eval", "Evaluate mapping results against ground truth");
    eval->require_subcommand(1);
    auto* traj = eval->add_subcommand(
        "traj", "Trajectory error: ATE after alignment, error from the initial pose, RPE");
    commands[traj] = livgm::apps::addEvalTrajCommand(*traj);
    auto* images = eval->add_subcommand(
        "images", "Image quality of renders against references: PSNR and SSIM per image and mean");
    commands[images] = livgm::apps::addEvalImagesCommand(*images);
    auto* evalMap = eval->add_subcommand(
        "map", "A trained Gaussian map against the synthetic world: novel views (held out and off the walk), geometry");
    commands[evalMap] = livgm::apps::addEvalMapCommand(*evalMap);
    auto* render = app.add_subcommand("render", "Render a Gaussian map (3DGS PLY) from the poses of a TUM file");
    commands[render] = livgm::apps::addRenderCommand(*render);

    auto* syncd = app.add_subcommand(
        "syncd", "The sync service: camera trigger and PPS on GPIO, GPRMC, edge capture, PTP watch");
    commands[syncd] = livgm::apps::addSyncdCommand(*syncd);
    auto* doctor = app.add_subcommand(
        "doctor", "Check a rig before a session: devices, links, CAN bitrate, clock, disk, service");
    commands[doctor] = livgm::apps::addDoctorCommand(*doctor);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // Help and version exit 0; anything else is bad usage, exit 2 (CLI11 says why).
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    // Logs go to stderr: stdout carries results (the log path, --json) for scripts.
    spdlog::set_default_logger(spdlog::stderr_color_mt("livgm"));
    // On a terminal each log line first erases the line it starts on: the live status line of
    // `livgm record` is redrawn there, and a log line must not be appended to it.
    spdlog::set_pattern(isatty(STDERR_FILENO) == 1 ? "\r\033[K%H:%M:%S.%e %^%l%$ %v"
                                                   : "%H:%M:%S.%e %^%l%$ %v");
    for (const auto& [sub, run] : commands) {
        if (sub->parsed()) return run();
    }
    return 2;
}
