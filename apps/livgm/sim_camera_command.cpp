// SPDX-License-Identifier: MIT
// livgm sim camera: the simulated MV-CA013 as its own process, serving the synthetic world's
// images over GigE Vision, for trying the camera driver or any GigE Vision client (Aravis's
// arv-camera-test-0.8, arv-viewer-0.8) without hardware.
#include <spdlog/spdlog.h>

#include <cmath>
#include <csignal>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/drivers/simulated_camera.hpp"

namespace livgm::apps {
namespace {

volatile std::sig_atomic_t gStop = 0;

struct SimCameraArgs {
    std::string ip = "127.0.0.1";
    std::string serial = "SIMCA013";
    std::string rig;
    std::string scene = "box_room";
    std::string trajectory = "circle_walk";
    std::string duration = "0";
};

// The MV-CA013 as the rig has it: 1280 x 1024 BayerRG8, about 70 x 58 degrees.
core::CameraDescription mvCa013() {
    core::CameraDescription c;
    c.name = "camera";
    c.driver = "aravis";
    c.width = 1280, c.height = 1024;
    c.rateHz = 10;
    c.encoding = "bayer_rggb8";
    const double f = 640 / std::tan(35 * M_PI / 180);
    c.intrinsics = {f, f, 640, 512};
    c.distortion = {0, 0, 0, 0, 0};
    return c;
}

int runSimCamera(const SimCameraArgs& a) {
    const auto duration = core::parseDuration(a.duration);
    if (!duration.isOk()) {
        std::cerr << "livgm sim camera: --duration: " << duration.status().message() << "\n";
        return 2;
    }
    core::CameraDescription camera = mvCa013();
    core::WorldDescription world;
    world.scene = a.scene;
    world.trajectory = a.trajectory;
    if (!a.rig.empty()) {
        auto rig = core::loadRigDescription(a.rig);
        if (!rig.isOk()) {
            std::cerr << "livgm sim camera: " << rig.status().message() << "\n";
            return 2;
        }
        if (rig->cameras.empty()) {
            std::cerr << "livgm sim camera: " << a.rig << " has no camera to simulate\n";
            return 2;
        }
        camera = rig->cameras.front();
        if (rig->hasWorld) world = rig->world;
    }
    camera.aravis.simulator.enabled = true;
    camera.aravis.simulator.ip = a.ip;
    camera.aravis.simulator.serial = a.serial;
    auto device = drivers::createSimulatedGigeCamera(camera, world, core::rigNow());
    if (!device.isOk()) {
        std::cerr << "livgm sim camera: " << device.status().message() << "\n";
        return 2;
    }
    core::Bus unused;  // the simulator publishes nothing: it talks GigE Vision
    core::Status s = device.value()->configure(unused);
    if (s.isOk()) s = device.value()->start();
    if (!s.isOk()) {
        std::cerr << "livgm sim camera: " << s.message() << "\n";
        return 1;
    }
    std::signal(SIGINT, [](int) { gStop = 1; });
    std::signal(SIGTERM, [](int) { gStop = 1; });
    const auto deadline = std::chrono::steady_clock::now() + duration.value();
    while (!gStop && (duration->count() == 0 || std::chrono::steady_clock::now() < deadline)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    (void)device.value()->stop();
    for (const auto& [k, v] : device.value()->counters()) spdlog::info("{}: {}", k, v);
    return 0;
}

}  // namespace

Command addSimCameraCommand(CLI::App& app) {
    auto a = std::make_shared<SimCameraArgs>();
    app.add_option("--ip", a->ip,
                   "Address to serve GigE Vision on (an address an interface holds: Aravis's "
                   "fake camera binds only those)")
        ->capture_default_str();
    app.add_option("--serial", a->serial, "Serial number it reports (1 to 15 characters)")
        ->capture_default_str();
    app.add_option("--rig", a->rig,
                   "Take the camera (its size, encoding, intrinsics, exposure) and the world from "
                   "this rig file's first camera; without it, a 1280x1024 BayerRG8 MV-CA013");
    app.add_option("--scene", a->scene, "Scene of sim/scenes/ the camera sees (without --rig)")
        ->capture_default_str();
    app.add_option("--trajectory", a->trajectory, "circle_walk, handheld_walk or still (without --rig)")
        ->check(CLI::IsMember({"circle_walk", "handheld_walk", "still"}))
        ->capture_default_str();
    app.add_option("--duration", a->duration, "Run this long (0: until Ctrl-C or SIGTERM)")
        ->capture_default_str();
    return [a] { return runSimCamera(*a); };
}

}  // namespace livgm::apps
