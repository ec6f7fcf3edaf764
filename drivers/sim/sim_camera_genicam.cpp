// SPDX-License-Identifier: MIT
#include "sim_camera_genicam.hpp"

#include <arv.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <regex>

namespace livgm::drivers::sim {
namespace {

// An IntReg node on the device port, big-endian and unsigned as the bootstrap registers are;
// `cached` false: each read must reach the camera.
std::string registerNode(const char* name, uint32_t address, int length, const char* access, bool cached = true) {
    return fmt::format(R"(
	<IntReg Name="{}" NameSpace="Custom">
		<Address>0x{:x}</Address>
		<Length>{}</Length>
		<AccessMode>{}</AccessMode>
		<pPort>Device</pPort>{}
		<Sign>Unsigned</Sign>
		<Endianess>BigEndian</Endianess>
	</IntReg>
)",
                       name, address, length, access, cached ? "" : "\n\t\t<Cachable>NoCache</Cachable>");
}

// Named as on GigE Vision cameras (the Hikrobot MV-CA013 family among them).
std::string timestampFeatures() {
    return R"(
	<Command Name="GevTimestampControlLatch" NameSpace="Standard">
		<Description>Latches the timestamp counter into GevTimestampValue.</Description>
		<pValue>GevTimestampControlRegister</pValue>
		<CommandValue>2</CommandValue>
	</Command>
)" + registerNode("GevTimestampControlRegister", kTimestampControlRegister, 4, "WO") +
           R"(
	<Integer Name="GevTimestampValue" NameSpace="Standard">
		<Description>The timestamp counter as last latched, in ticks.</Description>
		<pValue>GevTimestampValueRegister</pValue>
	</Integer>
)" + registerNode("GevTimestampValueRegister", kTimestampValueRegister, 8, "RO", false) +
           R"(
	<Integer Name="GevTimestampTickFrequency" NameSpace="Standard">
		<Description>Ticks of the timestamp counter per second.</Description>
		<pValue>GevTimestampTickFrequencyRegister</pValue>
	</Integer>
)" + registerNode("GevTimestampTickFrequencyRegister", kTimestampTickFrequencyRegister, 8, "RO") + "\n";
}

core::Status unknownFile(const std::string& what) {
    return core::Status(core::StatusCode::Internal,
                        "this Aravis's fake-camera GenICam file is not the one the simulated camera knows (" +
                            what + ")");
}

}  // namespace

core::Result<std::string> simulatedCameraGenicam(const std::string& serial, bool bridgeLine0) {
    ArvFakeCamera* stock = arv_fake_camera_new(serial.c_str());
    size_t size = 0;
    const char* xml = arv_fake_camera_get_genicam_xml(stock, &size);
    std::string text(xml ? xml : "", xml ? size : 0);
    g_object_unref(stock);
    const auto end = text.rfind("</RegisterDescription>");
    if (end == std::string::npos) return unknownFile("no </RegisterDescription>");
    if (text.find("GevTimestampControlLatch") != std::string::npos) return unknownFile("it has a timestamp latch");
    text.insert(end, timestampFeatures());
    if (bridgeLine0) {
        const std::regex line0(R"((<EnumEntry Name="Line0"[^>]*>\s*<Value>)0(</Value>))");
        const std::regex software(R"((<EnumEntry Name="Software"[^>]*>\s*<Value>)1(</Value>))");
        if (!std::regex_search(text, line0) || !std::regex_search(text, software)) {
            return unknownFile("TriggerSource Line0 = 0, Software = 1");
        }
        text = std::regex_replace(text, line0, "$011$2");
        text = std::regex_replace(text, software, "$012$2");
    }
    return text;
}

core::Result<std::string> writeSimulatedCameraGenicam(const std::string& serial, bool bridgeLine0) {
    auto text = simulatedCameraGenicam(serial, bridgeLine0);
    if (!text.isOk()) return text.status();
    char path[] = "/tmp/livgm-sim-camera-XXXXXX.xml";
    const int fd = mkstemps(path, 4);
    if (fd < 0) return core::Status(core::StatusCode::Unavailable, "cannot write the simulated camera's GenICam file in /tmp");
    const bool written = write(fd, text->data(), text->size()) == static_cast<ssize_t>(text->size());
    close(fd);
    if (!written) {
        std::remove(path);
        return core::Status(core::StatusCode::Unavailable, "cannot write the simulated camera's GenICam file in /tmp (disk full?)");
    }
    return std::string(path);
}

}  // namespace livgm::drivers::sim
