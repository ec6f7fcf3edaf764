// SPDX-License-Identifier: MIT
// What Aravis does not do for a USB3 Vision camera, through libusb: read the link speed the
// camera enumerated at (a camera on a USB 2 port cannot carry the MV-CA013's 1280x1024 at
// 30 Hz), and reset a camera that enumerates but does not answer. The decisions are plain
// functions, tested without a device; the libusb calls are always compiled.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::drivers::camera {

// The Hikrobot USB vendor id (public udev rules; no vendor document, see the notes).
inline constexpr uint16_t kHikrobotVendorId = 0x2bdf;

struct LinkBudget {
    std::string link;     // "USB 2 high speed (480 Mb/s)"
    double usableMBps;    // what a USB3 Vision stream carries on it, about
    double neededMBps;    // width x height x bytes per pixel x rate
    bool enough;
    std::string advice;   // empty when enough
};

// `libusbSpeed` is a libusb_speed value (LIBUSB_SPEED_HIGH = 3, SUPER = 4, SUPER_PLUS = 5).
LinkBudget linkBudget(int libusbSpeed, uint32_t width, uint32_t height, uint32_t bytesPerPixel,
                      double rateHz);

// At most one reset a minute: a camera that keeps failing is not reset in a loop.
class ResetLimiter {
  public:
    explicit ResetLimiter(std::chrono::seconds spacing = std::chrono::seconds(60)) : spacing_(spacing) {}
    bool mayReset(std::chrono::steady_clock::time_point now);

  private:
    std::chrono::seconds spacing_;
    std::optional<std::chrono::steady_clock::time_point> last_;
};

// The libusb speed of the USB device with this vendor id and serial number, if one is on the
// bus (and readable: reading the serial needs the device's udev permissions).
std::optional<int> usbSpeedOf(uint16_t vendorId, const std::string& serial);
// Resets that device (libusb_reset_device): it re-enumerates, as when replugged.
core::Status resetUsbDevice(uint16_t vendorId, const std::string& serial);

}  // namespace livgm::drivers::camera
