// The camera's frame clock and pixel formats (drivers/camera), without a camera.
#include <gtest/gtest.h>

#include "../../../drivers/camera/frame_clock.hpp"
#include "../../../drivers/camera/pixel_format.hpp"

namespace livgm::drivers::camera {
namespace {

TEST(FrameClock, TakesTheLeastDelayedOffsetOfItsWindow) {
    FrameClock clock(4);
    const int64_t offset = 5'000'000'000;  // the device counts from 5 s before rig time zero
    // Host receive times are late by 3, 1, 2 ms: the 1 ms frame sets the offset.
    EXPECT_EQ(clock.toRig(100'000'000, 100'000'000 + offset + 3'000'000), 100'000'000 + offset + 3'000'000);
    clock.toRig(200'000'000, 200'000'000 + offset + 1'000'000);
    EXPECT_EQ(clock.toRig(300'000'000, 300'000'000 + offset + 2'000'000), 300'000'000 + offset + 1'000'000);
    // Four frames later the 1 ms frame has left the window.
    for (int i = 4; i < 8; ++i) clock.toRig(i * 100'000'000, i * 100'000'000 + offset + 2'000'000);
    EXPECT_EQ(*clock.offsetNs(), offset + 2'000'000);
}

TEST(FrameClock, AJumpOfTheDeviceClockStartsAgainAndALatchWins) {
    FrameClock clock;
    clock.toRig(1'000'000'000, 9'000'000'000);
    // The camera restarted: its clock is near zero again.
    EXPECT_EQ(clock.toRig(1'000'000, 10'000'000'000), 10'000'000'000);
    clock.latch(2'000'000, 10'000'500'000);
    EXPECT_EQ(*clock.offsetNs(), 9'998'500'000);
    // A camera without a clock stamps 0: its frames take their receive time.
    EXPECT_EQ(clock.toRig(0, 42), 42);
}

TEST(PixelFormat, NamesTheBayerOrdersAsRosAndGenicamDo) {
    EXPECT_EQ(pixelFormatForEncoding("bayer_rggb8")->genicam, "BayerRG8");
    EXPECT_EQ(pixelFormatForGenicam("BayerGB8")->encoding, "bayer_gbrg8");
    EXPECT_EQ(pixelFormatForEncoding("rgb8")->bytesPerPixel, 3u);
    EXPECT_FALSE(pixelFormatForGenicam("Mono12Packed"));
    EXPECT_FALSE(pixelFormatForEncoding("16UC1"));
}

}  // namespace
}  // namespace livgm::drivers::camera
