// SPDX-License-Identifier: MIT
// The livgm subcommands. Each registers its options on the CLI and returns the exit code:
// 0 success, 1 runtime failure, 2 bad usage or bad input (DESIGN.md §7).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace livgm::apps {

using Command = std::function<int()>;

Command addRecordCommand(CLI::App& app);
Command addLogInfoCommand(CLI::App& log);
Command addLogRecoverCommand(CLI::App& app);
Command addSimAviaCommand(CLI::App& app);
Command addSimCameraCommand(CLI::App& app);
Command addSimWorldCommand(CLI::App& app);
Command addSimExportCommand(CLI::App& app);
Command addSimRenderCommand(CLI::App& app);
Command addEvalTrajCommand(CLI::App& app);
Command addLioCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addEvalImagesCommand(CLI::App& app);
Command addEvalMapCommand(CLI::App& app);
Command addReplayCommand(CLI::App& app);
Command addReportCommand(CLI::App& app);
Command addDemoCommand(CLI::App& app);
Command addTrainCommand(CLI::App& app);
Command addSyncdCommand(CLI::App& app);
Command addDoctorCommand(CLI::App& app);

}  // namespace livgm::apps
