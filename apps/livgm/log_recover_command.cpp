// SPDX-License-Identifier: MIT
// livgm log recover: a valid, indexed MCAP from a log the recorder could not close.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "livgm/recorder/log_recovery.hpp"

namespace livgm::apps {

Command addLogRecoverCommand(CLI::App& app) {
    struct Args {
        std::string file, out;
    };
    auto a = std::make_shared<Args>();
    app.add_option("file", a->file, "The damaged log")->required();
    app.add_option("-o,--out", a->out,
                   "Where to write the recovered log (default: FILE with .recovered.mcap)");
    app.footer(
        "Keeps every message of every complete chunk; the chunk open at the crash is lost. An "
        "intact "
        "file is left alone. Exit code: 0 recovered or intact, 1 the recovered file could not be "
        "written, 2 not an MCAP file.");
    return [a] {
        std::string out = a->out;
        if (out.empty())
            out = std::filesystem::path(a->file).replace_extension("").string() + ".recovered.mcap";
        const auto report = recorder::recoverLog(a->file, out);
        if (!report.isOk()) {
            std::cerr << "livgm log recover: " << report.status().message() << "\n";
            return report.status().code() == core::StatusCode::InvalidInput ? 2 : 1;
        }
        if (!report->written) {
            std::cout << a->file << " is complete: nothing to recover, nothing written\n";
            return 0;
        }
        std::cout << a->file << " was " << recorder::toString(report->inputHealth) << " ("
                  << report->inputDetail << ")\nrecovered " << report->messages << " messages in "
                  << report->chunks << " chunks into " << out << "; " << report->lostBytes
                  << " bytes after the last complete chunk were lost\n";
        return 0;
    };
}

}  // namespace livgm::apps
