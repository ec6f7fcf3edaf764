// The USB3 Vision link checks of the camera driver (drivers/camera/usb_link), without a device.
#include <gtest/gtest.h>
#include <libusb.h>

#include "../../../drivers/camera/usb_link.hpp"

namespace livgm::drivers::camera {
namespace {

TEST(UsbLink, AnMvCa013OnAUsb2PortIsToldWhatItNeeds) {
    // 1280 x 1024 BayerRG8 at 30 Hz: 39.3 MB/s, more than USB 2 carries.
    const auto usb2 = linkBudget(LIBUSB_SPEED_HIGH, 1280, 1024, 1, 30);
    EXPECT_FALSE(usb2.enough);
    EXPECT_NEAR(usb2.neededMBps, 39.3, 0.1);
    EXPECT_NE(usb2.advice.find("USB 2 high speed"), std::string::npos) << usb2.advice;
    EXPECT_NE(usb2.advice.find("39.3 MB/s"), std::string::npos) << usb2.advice;
    EXPECT_NE(usb2.advice.find("USB 3 port"), std::string::npos) << usb2.advice;
    // At 10 Hz it fits; on SuperSpeed anything the sensor does fits.
    EXPECT_TRUE(linkBudget(LIBUSB_SPEED_HIGH, 1280, 1024, 1, 10).enough);
    EXPECT_TRUE(linkBudget(LIBUSB_SPEED_SUPER, 1280, 1024, 1, 170).enough);
    EXPECT_TRUE(linkBudget(LIBUSB_SPEED_SUPER, 1280, 1024, 1, 30).advice.empty());
}

TEST(UsbLink, AStuckCameraIsResetAtMostOnceAMinute) {
    ResetLimiter limiter;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(limiter.mayReset(t0));
    EXPECT_FALSE(limiter.mayReset(t0 + std::chrono::seconds(1)));
    EXPECT_FALSE(limiter.mayReset(t0 + std::chrono::seconds(59)));
    EXPECT_TRUE(limiter.mayReset(t0 + std::chrono::seconds(60)));
}

TEST(UsbLink, NoSuchDeviceIsNotFoundNotACrash) {
    // This machine has no Hikrobot camera: the libusb path runs and finds nothing.
    EXPECT_FALSE(usbSpeedOf(kHikrobotVendorId, "NO-SUCH-SERIAL").has_value());
    EXPECT_EQ(resetUsbDevice(kHikrobotVendorId, "NO-SUCH-SERIAL").code(), core::StatusCode::NotFound);
}

}  // namespace
}  // namespace livgm::drivers::camera
