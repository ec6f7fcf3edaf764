// SPDX-License-Identifier: MIT
#include "usb_link.hpp"

#include <libusb.h>

#include <fmt/format.h>

#include <memory>

namespace livgm::drivers::camera {

LinkBudget linkBudget(int libusbSpeed, uint32_t width, uint32_t height, uint32_t bytesPerPixel,
                      double rateHz) {
    LinkBudget b;
    // Usable payload rates, well under the signalling rates: USB 2's bulk transfers carry
    // 30-40 MB/s in practice (35 taken); USB3 Vision cameras on 5 Gb/s SuperSpeed quote about
    // 380 MB/s. Approximate: a warning, not a refusal.
    switch (libusbSpeed) {
        case LIBUSB_SPEED_LOW: b.link = "USB 1 low speed (1.5 Mb/s)", b.usableMBps = 0.1; break;
        case LIBUSB_SPEED_FULL: b.link = "USB 1 full speed (12 Mb/s)", b.usableMBps = 1; break;
        case LIBUSB_SPEED_HIGH: b.link = "USB 2 high speed (480 Mb/s)", b.usableMBps = 35; break;
        case LIBUSB_SPEED_SUPER: b.link = "USB 3 SuperSpeed (5 Gb/s)", b.usableMBps = 380; break;
        case LIBUSB_SPEED_SUPER_PLUS: b.link = "USB 3 SuperSpeed+ (10 Gb/s)", b.usableMBps = 760; break;
        default: b.link = "an unknown USB speed", b.usableMBps = 0; break;
    }
    b.neededMBps = static_cast<double>(width) * height * bytesPerPixel * rateHz / 1e6;
    b.enough = b.usableMBps == 0 || b.neededMBps <= b.usableMBps;
    if (!b.enough) {
        b.advice = fmt::format(
            "the camera is on {}, which carries about {:.0f} MB/s; {}x{} at {} Hz needs {:.1f} "
            "MB/s: plug it into a USB 3 port (blue, or marked SS) with a USB 3 cable, or lower "
            "the rate or the size",
            b.link, b.usableMBps, width, height, rateHz, b.neededMBps);
    }
    return b;
}

bool ResetLimiter::mayReset(std::chrono::steady_clock::time_point now) {
    if (last_ && now - *last_ < spacing_) return false;
    last_ = now;
    return true;
}

namespace {

struct UsbContext {
    libusb_context* context = nullptr;
    UsbContext() {
        if (libusb_init(&context) != 0) context = nullptr;
    }
    ~UsbContext() {
        if (context) libusb_exit(context);
    }
};

// Calls `found` with the open handle of the device with this vendor id and serial; false when
// there is none (or none we may open).
template <typename Found>
bool withDevice(uint16_t vendorId, const std::string& serial, Found&& found) {
    UsbContext usb;
    if (!usb.context) return false;
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(usb.context, &list);
    bool done = false;
    for (ssize_t i = 0; i < n && !done; ++i) {
        libusb_device_descriptor descriptor{};
        if (libusb_get_device_descriptor(list[i], &descriptor) != 0 || descriptor.idVendor != vendorId) continue;
        libusb_device_handle* handle = nullptr;
        if (libusb_open(list[i], &handle) != 0) continue;
        unsigned char text[128] = {};
        const int length = descriptor.iSerialNumber
                               ? libusb_get_string_descriptor_ascii(handle, descriptor.iSerialNumber, text, sizeof text)
                               : 0;
        if (length > 0 && serial == std::string(reinterpret_cast<char*>(text), static_cast<size_t>(length))) {
            found(list[i], handle);
            done = true;
        }
        libusb_close(handle);
    }
    if (list) libusb_free_device_list(list, 1);
    return done;
}

}  // namespace

std::optional<int> usbSpeedOf(uint16_t vendorId, const std::string& serial) {
    std::optional<int> speed;
    withDevice(vendorId, serial, [&](libusb_device* device, libusb_device_handle*) {
        speed = libusb_get_device_speed(device);
    });
    return speed;
}

core::Status resetUsbDevice(uint16_t vendorId, const std::string& serial) {
    int result = 0;
    const bool found = withDevice(vendorId, serial, [&](libusb_device*, libusb_device_handle* handle) {
        result = libusb_reset_device(handle);
    });
    if (!found) {
        return core::Status(core::StatusCode::NotFound,
                            fmt::format("no USB device {:04x} with serial {} to reset", vendorId, serial));
    }
    // NOT_FOUND from the reset itself means the device re-enumerated: that is the reset.
    if (result == 0 || result == LIBUSB_ERROR_NOT_FOUND) return core::Status::ok();
    return core::Status(core::StatusCode::IoError,
                        fmt::format("libusb_reset_device on {:04x} serial {}: {}", vendorId, serial,
                                    libusb_error_name(result)));
}

}  // namespace livgm::drivers::camera
