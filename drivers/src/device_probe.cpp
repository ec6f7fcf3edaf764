// SPDX-License-Identifier: MIT
#include "livgm/drivers/device_probe.hpp"

#include "../l515/l515_discovery.hpp"
#include "../l515/linux_video_device.hpp"

#include <arv.h>
#include <net/if.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "../livox/discovery_listener.hpp"
#include "livgm/core/command_output.hpp"

namespace livgm::drivers {
namespace {

using Level = ProbeResult::Level;

ProbeResult result(std::string check, Level level, std::string detail) {
    return {std::move(check), level, std::move(detail)};
}

// A device node the services' user must read and write.
ProbeResult nodeAccess(const std::string& check, const std::string& path, const std::string& group) {
    if (::access(path.c_str(), F_OK) != 0)
        return result(check, Level::Failed, path + " does not exist: is the device plugged in, and named by udev/99-livgm.rules?");
    if (::access(path.c_str(), R_OK | W_OK) != 0)
        return result(check, Level::Failed, path + " is not readable and writable by this user: add it to the " + group + " group (udev/99-livgm.rules gives the node to it)");
    return result(check, Level::Ok, path + " is there and usable");
}

// A number after `"key":` in JSON text, for the one field of `ip -json` we need.
std::optional<long long> jsonNumber(const std::string& text, const std::string& key) {
    const auto at = text.find("\"" + key + "\":");
    if (at == std::string::npos) return std::nullopt;
    return std::atoll(text.c_str() + at + key.size() + 3);
}

ProbeResult probeLivox(const core::LidarDescription& d, std::chrono::milliseconds wait) {
    const std::string check = "lidar " + d.name;
    if (d.livox.simulator.enabled) return result(check, Level::Skipped, "simulated: the recorder starts it");
    auto listener = livox::DiscoveryListener::forPort(d.livox.discoveryPort);
    if (!listener.isOk())
        return result(check, Level::Failed, "cannot listen on UDP port " + std::to_string(d.livox.discoveryPort) + ": " +
                                                listener.status().message() + " (is the recorder already running?)");
    std::mutex mutex;
    std::vector<std::pair<std::string, uint32_t>> heard;
    const int id = listener.value()->subscribe([&](const livox::Broadcast& b, const net::Endpoint& from) {
        std::lock_guard lock(mutex);
        heard.emplace_back(b.broadcastCode, from.address);
    });
    std::this_thread::sleep_for(wait);
    listener.value()->unsubscribe(id);
    std::lock_guard lock(mutex);
    for (const auto& [code, address] : heard) {
        if (!d.livox.broadcastCode.empty() && code != d.livox.broadcastCode) continue;
        if (!net::localAddressFacing(address))
            return result(check, Level::Failed, code + " broadcasts from " + net::formatIpv4(address) +
                                                    ", but no local interface is in its subnet: address the LiDAR port (systemd/network/10-livgm-lidar.network)");
        return result(check, Level::Ok, code + " heard from " + net::formatIpv4(address));
    }
    std::string others;
    for (const auto& [code, address] : heard) others += " " + code;
    return result(check, Level::Failed,
                  "no broadcast" + (d.livox.broadcastCode.empty() ? std::string() : " from " + d.livox.broadcastCode) +
                      " in " + std::to_string(wait.count()) + " ms" + (others.empty() ? "" : " (heard:" + others + ")") +
                      ": check the LiDAR's power, its cable and the LiDAR port (ip addr show lidar0)");
}

ProbeResult probeCamera(const core::CameraDescription& d) {
    const std::string check = "camera " + d.name;
    if (d.driver != "aravis") return result(check, Level::Skipped, "simulated: the recorder renders it");
    if (d.aravis.simulator.enabled) return result(check, Level::Skipped, "simulated: the recorder starts it");
    if (net::parseIpv4(d.aravis.device)) {
        // A GigE Vision camera named by address needs no discovery broadcast: ask it directly.
        GError* error = nullptr;
        ArvCamera* camera = arv_camera_new(d.aravis.device.c_str(), &error);
        if (!camera) {
            const std::string why = error ? error->message : "no answer";
            if (error) g_error_free(error);
            return result(check, Level::Failed, "no GigE Vision camera answers at " + d.aravis.device + " (" + why +
                                                    "): check its power, the link and its address");
        }
        const auto text = [](const char* t) { return std::string(t ? t : "?"); };
        const std::string who = text(arv_camera_get_vendor_name(camera, nullptr)) + " " +
                                text(arv_camera_get_model_name(camera, nullptr)) + " " +
                                text(arv_camera_get_device_serial_number(camera, nullptr));
        g_object_unref(camera);
        return result(check, Level::Ok, who + " at " + d.aravis.device);
    }
    arv_update_device_list();
    const unsigned n = arv_get_n_devices();
    std::string found;
    for (unsigned i = 0; i < n; ++i) {
        const std::string id = arv_get_device_id(i) ? arv_get_device_id(i) : "";
        const std::string serial = arv_get_device_serial_nbr(i) ? arv_get_device_serial_nbr(i) : "";
        const std::string address = arv_get_device_address(i) ? arv_get_device_address(i) : "";
        if (d.aravis.device.empty() || d.aravis.device == id || d.aravis.device == serial || d.aravis.device == address)
            return result(check, Level::Ok, id + " (" + arv_get_device_protocol(i) + ")");
        found += " " + id;
    }
    return result(check, Level::Failed,
                  (d.aravis.device.empty() ? std::string("no camera found") : "camera '" + d.aravis.device + "' not found") +
                      (found.empty() ? "" : " (found:" + found + ")") +
                      ": check its USB3 cable (a USB2 port will not do), or the GigE link; arv-tool-0.8 lists what Aravis sees");
}

// An L515 stream: its node found (by USB id, or the path named) and offering the stream's
// format. It asks the node (QUERYCAP, ENUM_FMT) without setting a format or streaming.
ProbeResult probeL515(const core::CameraDescription& d) {
    const std::string check = "camera " + d.name;
    if (d.l515.simulated) return result(check, Level::Skipped, "simulated: the recorder starts it");
    const auto kind = l515::streamKindOf(d.encoding);
    if (!kind) return result(check, Level::Failed, "encoding " + d.encoding + " is no L515 stream");
    auto node = l515::openL515Node(*kind, d.l515.device, d.l515.serial, "/sys", "/dev", l515::LinuxVideoDevice::open);
    if (!node.isOk()) return result(check, Level::Failed, node.status().message());
    return result(check, Level::Ok, std::string(l515::toString(*kind)) + " stream on " + node.value()->path());
}

ProbeResult probeCan(const core::ImuDescription& d) {
    const std::string check = "imu " + d.name;
    if (d.can.simulated) return result(check, Level::Skipped, "simulated: the recorder starts it");
    const std::string& name = d.can.interface;
    if (::if_nametoindex(name.c_str()) == 0)
        return result(check, Level::Failed, "no interface " + name + ": is the CAN adapter plugged in, and named by udev/99-livgm.rules?");
    const std::string info = core::commandOutput("ip -json -details link show " + name + " 2>/dev/null");
    if (info.find("\"UP\"") == std::string::npos && info.find("LOWER_UP") == std::string::npos)
        return result(check, Level::Failed, name + " is down: systemd/network/10-livgm-can.network brings it up (networkctl status " + name + ")");
    const auto bitrate = jsonNumber(info, "bitrate");
    if (bitrate && *bitrate != d.can.bitrate)
        return result(check, Level::Failed, name + " runs at " + std::to_string(*bitrate) + " bit/s, the rig file says " +
                                                std::to_string(d.can.bitrate) + ": set BitRate= in its .network file");
    if (info.find("\"BUS-OFF\"") != std::string::npos)
        return result(check, Level::Failed, name + " is bus-off: check the wiring and the termination (hw/wiring.md)");
    return result(check, Level::Ok, name + " up" + (bitrate ? " at " + std::to_string(*bitrate) + " bit/s" : std::string()));
}

}  // namespace

const char* toString(ProbeResult::Level level) {
    switch (level) {
        case Level::Ok: return "ok";
        case Level::Warning: return "warn";
        case Level::Failed: return "FAIL";
        case Level::Skipped: return "skip";
    }
    return "?";
}

std::vector<ProbeResult> probeRigDevices(const core::RigDescription& rig, std::chrono::milliseconds wait) {
    std::vector<ProbeResult> results;
    for (const auto& d : rig.lidars) {
        if (d.driver == "livox") results.push_back(probeLivox(d, wait));
        else results.push_back(result("lidar " + d.name, Level::Skipped, "simulated: the recorder measures it"));
    }
    for (const auto& d : rig.imus) {
        if (d.driver == "canimu") results.push_back(probeCan(d));
        else results.push_back(result("imu " + d.name, Level::Skipped, "simulated: the recorder measures it"));
    }
    for (const auto& d : rig.cameras) results.push_back(d.driver == "l515" ? probeL515(d) : probeCamera(d));
    if (rig.sync.enabled) {
        if (rig.sync.gpioChip == "fake") {
            results.push_back(result("gpio", Level::Skipped, "a fake chip in the process"));
        } else {
            const std::string chip = rig.sync.gpioChip.rfind("/dev/", 0) == 0 ? rig.sync.gpioChip : "/dev/" + rig.sync.gpioChip;
            results.push_back(nodeAccess("gpio", chip, "gpio"));
        }
        if (rig.sync.gprmc.enabled) results.push_back(nodeAccess("gprmc port", rig.sync.gprmc.port, "dialout"));
    }
    return results;
}

}  // namespace livgm::drivers
