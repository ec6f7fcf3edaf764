// SPDX-License-Identifier: MIT
#include "jpeg_preview.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace livgm::drivers::camera {

JpegPreview::JpegPreview(int quality, double rateHz)
    : quality_(quality), periodNs_(static_cast<int64_t>(std::llround(1e9 / rateHz))) {}

std::shared_ptr<core::CompressedImage> JpegPreview::maybeEncode(const core::Image& image) {
    const int64_t t = image.header.stamp.nanoseconds();
    if (lastNs_ && t - *lastNs_ < periodNs_) return nullptr;
    const int rows = static_cast<int>(image.height), cols = static_cast<int>(image.width);
    cv::Mat bgr;
    // OpenCV names a Bayer pattern by its second row's first two pixels: ROS's rggb is its BG.
    if (image.encoding == "bayer_rggb8" || image.encoding == "bayer_bggr8" ||
        image.encoding == "bayer_gbrg8" || image.encoding == "bayer_grbg8" || image.encoding == "mono8") {
        const cv::Mat raw(rows, cols, CV_8UC1, const_cast<uint8_t*>(image.data.data()), image.step);
        const int code = image.encoding == "bayer_rggb8"   ? cv::COLOR_BayerBG2BGR
                         : image.encoding == "bayer_bggr8" ? cv::COLOR_BayerRG2BGR
                         : image.encoding == "bayer_gbrg8" ? cv::COLOR_BayerGR2BGR
                         : image.encoding == "bayer_grbg8" ? cv::COLOR_BayerGB2BGR
                                                           : cv::COLOR_GRAY2BGR;
        cv::cvtColor(raw, bgr, code);
    } else if (image.encoding == "rgb8") {
        const cv::Mat raw(rows, cols, CV_8UC3, const_cast<uint8_t*>(image.data.data()), image.step);
        cv::cvtColor(raw, bgr, cv::COLOR_RGB2BGR);
    } else {
        return nullptr;
    }
    auto jpeg = std::make_shared<core::CompressedImage>();
    jpeg->header = image.header;
    jpeg->format = "jpeg";
    cv::imencode(".jpg", bgr, jpeg->data, {cv::IMWRITE_JPEG_QUALITY, quality_});
    lastNs_ = t;
    return jpeg;
}

}  // namespace livgm::drivers::camera
