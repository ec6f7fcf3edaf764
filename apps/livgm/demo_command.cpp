// SPDX-License-Identifier: MIT
// livgm demo: the whole chain on the simulated rig, as a user would run it step by step:
// record the rig walking through a scene (every simulated driver, the live LIO and the live
// Gaussian map along), map the recording offline, evaluate both trajectories against the
// ground truth, train the Gaussian map offline too, and write the session report. Each step is this same binary's own subcommand, run as a child process, so
// the demo exercises exactly what a user types.
#include <spawn.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "livgm/sim/scene.hpp"

extern char** environ;

namespace livgm::apps {
namespace {

namespace fs = std::filesystem;

struct DemoOptions {
    std::string scene = "room";
    std::string duration = "60s";
    std::string out = "out";
    std::string rig = "hw/rigs/sim.yaml";
    int trainIterations = 1000;
};

// Runs `livgm ARGS...` and returns its exit code; its stdout is captured into `output`.
int runStep(const std::vector<std::string>& args, std::string* output = nullptr) {
    std::vector<std::string> full = {fs::read_symlink("/proc/self/exe").string()};
    full.insert(full.end(), args.begin(), args.end());
    std::cerr << "\n$ livgm";
    for (const auto& a : args) std::cerr << " " << a;
    std::cerr << "\n";
    int pipeFds[2];
    if (output && pipe(pipeFds) != 0) return 1;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (output) {
        posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
        posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
    }
    std::vector<char*> argv;
    for (auto& a : full) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (output) {
        close(pipeFds[1]);
        char buffer[4096];
        ssize_t n;
        while (spawned == 0 && (n = read(pipeFds[0], buffer, sizeof buffer)) > 0) {
            output->append(buffer, static_cast<size_t>(n));
            std::cout.write(buffer, n);
        }
        close(pipeFds[0]);
    }
    if (spawned != 0) return 1;
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

// The demo's rig: the simulated rig walking the scene's handheld walk (box_room keeps its
// circle).
std::string writeDemoRig(const DemoOptions& o, const std::string& path, std::string& error) {
    YAML::Node rig;
    try {
        rig = YAML::LoadFile(o.rig);
    } catch (const YAML::Exception& e) {
        error = o.rig + ": " + e.what();
        return "";
    }
    if (!rig["world"]) {
        error = o.rig + " has no world: the demo needs a simulated rig (hw/rigs/sim.yaml)";
        return "";
    }
    rig["world"]["scene"] = o.scene;
    rig["world"]["trajectory"] = o.scene == "box_room" ? "circle_walk" : "handheld_walk";
    rig["description"] = "livgm demo: " + o.rig + " in the scene " + o.scene;
    std::ofstream out(path);
    out << "# Written by livgm demo from " << o.rig << "\n" << YAML::Dump(rig) << "\n";
    if (!out) error = "cannot write " + path;
    return path;
}

std::string lastLine(const std::string& text) {
    std::istringstream in(text);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

int demo(const DemoOptions& o) {
    const auto scenes = sim::sceneNames();
    if (std::find(scenes.begin(), scenes.end(), o.scene) == scenes.end()) {
        std::cerr << "livgm demo: --scene: '" << o.scene << "' is not a scene of sim/scenes/\n";
        return 2;
    }
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) {
        std::cerr << "livgm demo: cannot create " << o.out << ": " << ec.message() << "\n";
        return 1;
    }
    std::string error;
    const std::string rig = writeDemoRig(o, o.out + "/demo_rig.yaml", error);
    if (rig.empty()) {
        std::cerr << "livgm demo: " << error << "\n";
        return 2;
    }
    std::cerr << "livgm demo: the simulated rig (" << o.rig << ") walks " << o.scene << " for "
              << o.duration << ": record with the live LIO and Gaussian map, map offline, evaluate, train offline, report";
    std::string logs;
    if (int rc = runStep({"record", "--rig", rig, "--duration", o.duration, "--out", o.out, "--lio", "--map"},
                         &logs);
        rc != 0) {
        return rc;
    }
    const std::string session = fs::path(lastLine(logs)).parent_path().string();
    std::string ignored;
    if (int rc = runStep({"lio", session, "--out", session + "/map_offline"}, &ignored); rc != 0)
        return rc;
    std::cerr << "live LIO against the ground truth:";
    if (int rc = runStep({"eval", "traj", "--gt", session + "/gt/trajectory.tum", "--est",
                          session + "/map/trajectory.tum"});
        rc != 0) {
        return rc;
    }
    std::cerr << "offline LIO against the ground truth:";
    if (int rc = runStep({"eval", "traj", "--gt", session + "/gt/trajectory.tum", "--est",
                          session + "/map_offline/trajectory.tum"});
        rc != 0) {
        return rc;
    }
    // The Gaussian map trained offline on the offline LIO, beside the one trained live.
    if (int rc = runStep({"train", session, "--out", session + "/map_offline", "--iterations",
                          std::to_string(o.trainIterations), "--downscale", "2"},
                         &ignored);
        rc != 0) {
        return rc;
    }
    if (int rc = runStep({"report", session}, &ignored); rc != 0) return rc;
    std::cerr << "\nlivgm demo: done. The session: " << session
              << "\n  open " << session << "/report.html in a browser\n";
    std::cout << session << "\n";
    return 0;
}

}  // namespace

Command addDemoCommand(CLI::App& app) {
    auto o = std::make_shared<DemoOptions>();
    std::string scenes;
    for (const auto& n : sim::sceneNames()) scenes += (scenes.empty() ? "" : ", ") + n;
    app.add_option("--scene", o->scene, "A scene of sim/scenes/: " + scenes)->capture_default_str();
    app.add_option("--duration", o->duration, "How long the rig walks (recorded in real time)")
        ->capture_default_str();
    app.add_option("--out", o->out, "Folder for the session folder")->capture_default_str();
    app.add_option("--rig", o->rig, "The simulated rig to walk with")->capture_default_str();
    app.add_option("--train-iterations", o->trainIterations, "Iterations of the offline livgm train on the recording")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    app.footer(
        "Runs livgm record --lio --map, livgm lio, livgm eval traj, livgm train and livgm report "
        "one after the other, printing each command; the session folder holds the log, gt/, map/ "
        "(the live LIO's and the Gaussian map trained while recording), map_offline/ (the "
        "offline LIO's and its Gaussian map) and report.html.");
    return [o] { return demo(*o); };
}

}  // namespace livgm::apps
