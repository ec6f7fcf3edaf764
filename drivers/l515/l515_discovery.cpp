// SPDX-License-Identifier: MIT
#include "l515_discovery.hpp"

#include <linux/videodev2.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <filesystem>
#include <fstream>

namespace livgm::drivers::l515 {
namespace fs = std::filesystem;
namespace {

std::string firstLine(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.pop_back();
    return line;
}

std::optional<uint32_t> hexAt(std::string_view text, size_t at, size_t digits) {
    if (at + digits > text.size()) return std::nullopt;
    uint32_t value = 0;
    const auto r = std::from_chars(text.data() + at, text.data() + at + digits, value, 16);
    if (r.ec != std::errc() || r.ptr != text.data() + at + digits) return std::nullopt;
    return value;
}

// The number in "video12", for the numeric order.
int nodeNumber(const std::string& name) {
    int n = 0;
    const auto digits = name.find_first_of("0123456789");
    if (digits == std::string::npos) return -1;
    std::from_chars(name.data() + digits, name.data() + name.size(), n);
    return n;
}

}  // namespace

std::optional<std::pair<uint16_t, uint16_t>> parseUsbModalias(std::string_view m) {
    if (m.substr(0, 5) != "usb:v" || m.size() < 14 || m[9] != 'p') return std::nullopt;
    const auto vendor = hexAt(m, 5, 4), product = hexAt(m, 10, 4);
    if (!vendor || !product) return std::nullopt;
    return std::pair{static_cast<uint16_t>(*vendor), static_cast<uint16_t>(*product)};
}

bool isL515(uint16_t vendor, uint16_t product) {
    return vendor == 0x8086 && (product == 0x0b64 || product == 0x0b3d || product == 0x0b68);
}

std::vector<VideoNodeInfo> findL515Nodes(const std::string& sysRoot, const std::string& devRoot) {
    std::vector<VideoNodeInfo> nodes;
    std::error_code ec;
    const fs::path classDir = fs::path(sysRoot) / "class" / "video4linux";
    for (const auto& entry : fs::directory_iterator(classDir, ec)) {
        const fs::path node = entry.path();
        // node/device is the USB interface; its parent the USB device with the serial.
        const auto ids = parseUsbModalias(firstLine(node / "device" / "modalias"));
        if (!ids || !isL515(ids->first, ids->second)) continue;
        VideoNodeInfo info;
        info.devicePath = (fs::path(devRoot) / node.filename()).string();
        info.name = firstLine(node / "name");
        info.vendor = ids->first, info.product = ids->second;
        info.interfaceNumber = static_cast<int>(hexAt(firstLine(node / "device" / "bInterfaceNumber"), 0, 2).value_or(255));
        const std::string index = firstLine(node / "index");
        info.index = index.empty() ? 0 : std::atoi(index.c_str());
        const fs::path usbDevice = fs::canonical(node / "device", ec).parent_path();
        if (!ec) info.serial = firstLine(usbDevice / "serial");
        nodes.push_back(std::move(info));
    }
    std::sort(nodes.begin(), nodes.end(), [](const VideoNodeInfo& a, const VideoNodeInfo& b) {
        return nodeNumber(fs::path(a.devicePath).filename()) < nodeNumber(fs::path(b.devicePath).filename());
    });
    return nodes;
}

core::Result<std::vector<uint32_t>> offeredFormats(VideoDevice& device) {
    std::vector<uint32_t> formats;
    for (uint32_t i = 0; i < 64; ++i) {
        v4l2_fmtdesc f{};
        f.index = i, f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        const int error = device.ioctl(VIDIOC_ENUM_FMT, &f);
        if (error == EINVAL) break;  // the end of the list
        if (error != 0) {
            return core::Status(core::StatusCode::IoError,
                                device.path() + ": VIDIOC_ENUM_FMT failed: " + errnoText(error));
        }
        formats.push_back(f.pixelformat);
    }
    return formats;
}

core::Result<std::unique_ptr<VideoDevice>> checkL515Node(StreamKind kind, std::unique_ptr<VideoDevice> node) {
    const uint32_t wanted = fourccOf(kind);
    v4l2_capability caps{};
    if (const int error = node->ioctl(VIDIOC_QUERYCAP, &caps); error != 0) {
        return core::Status(core::StatusCode::IoError, node->path() + ": not a V4L2 node (VIDIOC_QUERYCAP: " +
                                                           errnoText(error) + ")");
    }
    const uint32_t c = (caps.capabilities & V4L2_CAP_DEVICE_CAPS) ? caps.device_caps : caps.capabilities;
    if (!(c & V4L2_CAP_VIDEO_CAPTURE) || !(c & V4L2_CAP_STREAMING)) {
        return core::Status(core::StatusCode::InvalidInput,
                            node->path() + ": not a streaming capture node (a metadata node?)");
    }
    auto formats = offeredFormats(*node);
    if (!formats.isOk()) return formats.status();
    if (std::find(formats->begin(), formats->end(), wanted) != formats->end()) return node;
    std::string offered;
    for (uint32_t f : *formats) offered += (offered.empty() ? "" : ", ") + fourccText(f);
    return core::Status(core::StatusCode::InvalidInput,
                        node->path() + " offers " + (offered.empty() ? "no format" : offered) + ", not " +
                            fourccText(wanted) + " (the " + toString(kind) + " stream)");
}

core::Result<std::unique_ptr<VideoDevice>> openL515Node(StreamKind kind, const std::string& device,
                                                        const std::string& serial, const std::string& sysRoot,
                                                        const std::string& devRoot, const VideoDeviceOpener& open) {
    const auto check = [&](std::unique_ptr<VideoDevice> node) { return checkL515Node(kind, std::move(node)); };
    if (device != "auto") {
        auto node = open(device);
        if (!node.isOk()) return node.status();
        return check(std::move(node).value());
    }
    const auto nodes = findL515Nodes(sysRoot, devRoot);
    std::string seen;
    for (const auto& n : nodes) {
        if (n.index != 0 || (!serial.empty() && n.serial != serial)) continue;
        auto node = open(n.devicePath);
        if (!node.isOk()) {
            seen += "\n  " + node.status().message();
            continue;
        }
        auto checked = check(std::move(node).value());
        if (checked.isOk()) return checked;
        seen += "\n  " + checked.status().message();
    }
    std::string found;
    for (const auto& n : nodes) {
        found += "\n  " + n.devicePath + " (interface " + std::to_string(n.interfaceNumber) + ", serial " +
                 (n.serial.empty() ? "?" : n.serial) + (n.index != 0 ? ", metadata" : "") + ")";
    }
    return core::Status(core::StatusCode::NotFound,
                        "no L515 " + std::string(toString(kind)) + " node" +
                            (serial.empty() ? "" : " of serial " + serial) + " under " + sysRoot +
                            "/class/video4linux" + (nodes.empty() ? ": no L515 (8086:0b64) on USB; check the cable "
                                                                    "and `lsusb -d 8086:0b64`"
                                                                  : "; L515 nodes found:" + found + seen));
}

}  // namespace livgm::drivers::l515
