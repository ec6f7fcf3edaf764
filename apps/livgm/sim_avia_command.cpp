// SPDX-License-Identifier: MIT
// livgm sim avia: a simulated Avia as its own process, speaking Livox SDK 1 on loopback, for
// replay tests and for trying any SDK 1 host without hardware.
#include <spdlog/spdlog.h>

#include <csignal>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/drivers/simulated_avia.hpp"

namespace livgm::apps {
namespace {

volatile std::sig_atomic_t gStop = 0, gToggleError = 0, gToggleTimeSync = 0;

struct SimAviaArgs {
    drivers::SimulatedAviaSpec spec;
    std::string duration = "0";
    uint64_t seed = 1;
    std::string scene = "box_room";
    std::string trajectory = "circle_walk";
};

int runSimAvia(const SimAviaArgs& a) {
    const auto duration = core::parseDuration(a.duration);
    if (!duration.isOk()) {
        std::cerr << "livgm sim avia: --duration: " << duration.status().message() << "\n";
        return 2;
    }
    core::WorldDescription world;
    world.seed = a.seed;
    world.scene = a.scene;
    world.trajectory = a.trajectory;
    auto avia = drivers::createSimulatedAvia(a.spec, world, core::rigNow());
    if (!avia.isOk()) {
        std::cerr << "livgm sim avia: " << avia.status().message() << "\n";
        return 2;
    }
    core::Bus unused;  // the simulator publishes nothing: it talks UDP
    core::Status s = avia.value()->configure(unused);
    if (s.isOk()) s = avia.value()->start();
    if (!s.isOk()) {
        std::cerr << "livgm sim avia: " << s.message() << "\n";
        return s.code() == core::StatusCode::InvalidInput ? 2 : 1;
    }
    std::signal(SIGINT, [](int) { gStop = 1; });
    std::signal(SIGTERM, [](int) { gStop = 1; });
    std::signal(SIGUSR1, [](int) { gToggleError = 1; });
    std::signal(SIGUSR2, [](int) { gToggleTimeSync = 1; });
    spdlog::info(
        "simulated Avia {} at {}:65000, broadcasting to {}:{} (SIGUSR1 toggles the error state, "
        "SIGUSR2 the loss of its time-sync source)",
        a.spec.broadcastCode, a.spec.ip, a.spec.hostIp, a.spec.discoveryPort);
    bool error = false, syncLost = false;
    const auto deadline = std::chrono::steady_clock::now() + duration.value();
    while (!gStop && (duration->count() == 0 || std::chrono::steady_clock::now() < deadline)) {
        if (gToggleError) {
            gToggleError = 0;
            avia.value()->setErrorState(error = !error);
            spdlog::info("error state {}", error ? "on" : "off");
        }
        if (gToggleTimeSync) {
            gToggleTimeSync = 0;
            avia.value()->setTimeSyncLost(syncLost = !syncLost);
            spdlog::info("time-sync source {}", syncLost ? "lost" : "back");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    (void)avia.value()->stop();
    for (const auto& [k, v] : avia.value()->counters()) spdlog::info("{}: {}", k, v);
    return 0;
}

}  // namespace

Command addSimAviaCommand(CLI::App& app) {
    auto a = std::make_shared<SimAviaArgs>();
    auto& spec = a->spec;
    spec.initSeconds = 3;
    app.add_option("--ip", spec.ip, "Device address to bind (<ip>:65000), e.g. 127.0.0.2")
        ->required();
    app.add_option("--broadcast-code", spec.broadcastCode, "15-character broadcast code")
        ->capture_default_str();
    app.add_option("--return-mode", spec.returnMode, "Initial return mode; the host may change it")
        ->check(CLI::IsMember({"single", "dual", "triple"}))
        ->capture_default_str();
    app.add_option("--host", spec.hostIp, "Where broadcasts go")->capture_default_str();
    app.add_option("--discovery-port", spec.discoveryPort, "Host discovery port")
        ->capture_default_str();
    app.add_option("--init-seconds", spec.initSeconds,
                   "Time in the initialising state after a handshake")
        ->check(CLI::Range(0.0, 60.0))
        ->capture_default_str();
    app.add_option("--time-sync", spec.timeSync, "Timestamps: none, ptp, gps or pps")
        ->check(CLI::IsMember({"none", "ptp", "gps", "pps"}))
        ->capture_default_str();
    app.add_option("--duration", a->duration, "Run this long (0: until Ctrl-C or SIGTERM)")
        ->capture_default_str();
    app.add_option("--seed", a->seed, "Seed of the range noise and of the walk's gait")
        ->capture_default_str();
    app.add_option("--scene", a->scene, "Scene of sim/scenes/ the device sees")
        ->capture_default_str();
    app.add_option("--trajectory", a->trajectory, "circle_walk, handheld_walk or still")
        ->check(CLI::IsMember({"circle_walk", "handheld_walk", "still"}))
        ->capture_default_str();
    app.add_flag("--allow-non-loopback", spec.allowNonLoopback,
                 "Allow sending outside 127.0.0.0/8 (only on a network you own)");
    app.footer(
        "Commands (Livox SDK 1, set/id), each answered with the Avia's reply layout:\n" +
        drivers::simulatedAviaCommandTable() +
        "  Any other set or id, a wrong payload length or a bad value: a failure reply, counted.\n"
        "  Device messages: broadcast (0/0x00) once a second while no host is connected;\n"
        "  Push Abnormal Status (0/0x07) on a change to a warning or an error, then at 10 Hz.\n"
        "\n"
        "Faults:\n"
        "  SIGUSR1  toggles the error state (work state 4, motor and system errors in the status word)\n"
        "  SIGUSR2  toggles the loss of its time-sync source (status word abnormal, stamps since power-up)\n"
        "  A host that stops sending heartbeats is dropped after 5 s; the device broadcasts again.\n"
        "  The reboot command (0/0x0A) drops the host, goes silent for 1 s, and comes back on the IP\n"
        "  last set with 0/0x08, through the initialising state.\n"
        "  Counters at exit: commands refused, of bad length, unsupported, unknown; pushes; reboots.");
    return [a] { return runSimAvia(*a); };
}

}  // namespace livgm::apps
