// The camera's pixel formats (drivers/camera), without a camera.
#include <gtest/gtest.h>

#include "../../../drivers/camera/pixel_format.hpp"

namespace livgm::drivers::camera {
namespace {

TEST(PixelFormat, NamesTheBayerOrdersAsRosAndGenicamDo) {
    EXPECT_EQ(pixelFormatForEncoding("bayer_rggb8")->genicam, "BayerRG8");
    EXPECT_EQ(pixelFormatForGenicam("BayerGB8")->encoding, "bayer_gbrg8");
    EXPECT_EQ(pixelFormatForEncoding("rgb8")->bytesPerPixel, 3u);
    EXPECT_FALSE(pixelFormatForGenicam("Mono12Packed"));
    EXPECT_FALSE(pixelFormatForEncoding("16UC1"));
}

}  // namespace
}  // namespace livgm::drivers::camera
