// SPDX-License-Identifier: MIT
// JpegPreview: the optional low-rate JPEG of the camera's frames (rig file aravis.preview), for
// a preview on a laptop or a low-bandwidth session: the raw frames stay as they are; every
// 1/rate seconds one frame is demosaiced (OpenCV) and encoded at the configured quality.
#pragma once

#include <memory>
#include <optional>

#include "livgm/core/messages.hpp"

namespace livgm::drivers::camera {

class JpegPreview {
  public:
    JpegPreview(int quality, double rateHz);

    // The JPEG of `image` when one is due at its stamp, else nothing. An encoding the preview
    // cannot convert gives nothing either (the raw frame is still published).
    std::shared_ptr<core::CompressedImage> maybeEncode(const core::Image& image);

  private:
    int quality_;
    int64_t periodNs_;
    std::optional<int64_t> lastNs_;
};

}  // namespace livgm::drivers::camera
