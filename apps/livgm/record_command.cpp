// SPDX-License-Identifier: MIT
// livgm record: bring up the rig's devices, record every topic until the duration ends, a
// signal arrives or the disk gives out, then close the log and write session.json.
#include <iostream>

#include "commands.hpp"
#include "live_session.hpp"
#include "livgm/drivers/device_factory.hpp"

namespace livgm::apps {

Command addRecordCommand(CLI::App& app) {
    auto options = std::make_shared<LiveSessionOptions>();
    auto rigFile = std::make_shared<std::string>();
    app.add_option("--rig", *rigFile, "Rig description (hw/rigs/*.yaml)")->required();
    addLiveSessionOptions(app, *options,
                          "How long to record: 10s, 5m, ... (0: until Ctrl-C or SIGTERM)");
    app.footer(
        "The session goes to <out>/<YYYYmmdd-HHMMSS>-<rig>/ with rig.yaml, log_000.mcap, "
        "log_001.mcap, ... and session.json; the paths of the logs are printed on stdout when "
        "they are closed. On a terminal a status line shows rates, drops and disk space. Under "
        "systemd (Type=notify) it reports READY, STATUS and WATCHDOG. A simulated rig (a rig file "
        "with a world:) also gets gt/ (trajectory.tum, structure.ply, scene.yaml), and its walk "
        "begins once every device streams: still for world.still_s, then off.");
    return [options, rigFile] {
        LiveSession session;
        session.command = "livgm record";
        std::string error = loadLiveSession(*options, *rigFile, session);
        if (error.empty()) {
            auto sync = sync::SyncService::create(session.rig.sync);
            if (sync.isOk()) session.sync = std::move(sync).value();
            else error = session.rig.sourceFile + ": sync: " + sync.status().message();
        }
        if (error.empty()) {
            auto devices = drivers::createDevices(session.rig, drivers::DeviceMode::Live, {},
                                                  &session.world, session.sync.get());
            if (devices.isOk()) session.devices = std::move(devices).value();
            else error = devices.status().message();
        }
        if (!error.empty()) {
            std::cerr << "livgm record: " << error << "\n";
            return 2;
        }
        return runLiveSession(*options, session);
    };
}

}  // namespace livgm::apps
