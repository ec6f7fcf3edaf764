// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/keyframes.hpp"

#include <opencv2/imgproc.hpp>

#include "livgm/mapping/log/session_reader.hpp"

namespace livgm::mapping::gaussians {

using core::Status;
using core::StatusCode;

core::Result<std::vector<float>> planarRgb(const core::Image& image, int downscale, int& width,
                                           int& height) {
    const int w = static_cast<int>(image.width), h = static_cast<int>(image.height);
    if (w <= 0 || h <= 0 || image.data.size() < size_t(image.step) * image.height)
        return Status(StatusCode::InvalidInput, "an image of " + std::to_string(w) + " x " +
                                                    std::to_string(h) + " holds too few bytes");
    const cv::Mat raw(h, w, image.encoding == "rgb8" ? CV_8UC3 : CV_8UC1,
                      const_cast<uint8_t*>(image.data.data()), image.step);
    cv::Mat rgb;
    if (image.encoding == "bayer_rggb8") {
        cv::cvtColor(raw, rgb, cv::COLOR_BayerBG2RGB);  // OpenCV names RGGB by its second row
    } else if (image.encoding == "rgb8") {
        rgb = raw;
    } else if (image.encoding == "mono8") {
        cv::cvtColor(raw, rgb, cv::COLOR_GRAY2RGB);
    } else {
        return Status(StatusCode::InvalidInput,
                      "camera frames in '" + image.encoding +
                          "' cannot be trained on (bayer_rggb8, rgb8 and mono8 can)");
    }
    if (downscale > 1) {
        cv::Mat small;
        cv::resize(rgb, small, cv::Size(w / downscale, h / downscale), 0, 0, cv::INTER_AREA);
        rgb = small;
    }
    width = rgb.cols, height = rgb.rows;
    std::vector<float> planar(size_t(3) * width * height);
    for (int r = 0; r < height; ++r) {
        const uint8_t* row = rgb.ptr<uint8_t>(r);
        for (int c = 0; c < width; ++c)
            for (int k = 0; k < 3; ++k)
                planar[size_t(k) * width * height + size_t(r) * width + c] = row[3 * c + k] / 255.0f;
    }
    return planar;
}

PinholeCamera scaledCamera(const core::CameraDescription& camera, int downscale) {
    const double s = 1.0 / std::max(downscale, 1);
    PinholeCamera p;
    p.width = static_cast<int>(camera.width) / std::max(downscale, 1);
    p.height = static_cast<int>(camera.height) / std::max(downscale, 1);
    p.fx = camera.intrinsics[0] * s, p.fy = camera.intrinsics[1] * s;
    // Pixel centres at +0.5: the principal point scales about the image's corner.
    p.cx = (camera.intrinsics[2] + 0.5) * s - 0.5, p.cy = (camera.intrinsics[3] + 0.5) * s - 0.5;
    return p;
}

Eigen::Isometry3d worldFromOptical(const Eigen::Isometry3d& worldFromBody,
                                   const Eigen::Isometry3d& bodyFromCamera) {
    // The rig's camera frame (x forward, y left, z up) ← the optical frame.
    Eigen::Isometry3d cameraFromOptical = Eigen::Isometry3d::Identity();
    cameraFromOptical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    return worldFromBody * bodyFromCamera * cameraFromOptical;
}

Status trainableCamera(const core::CameraDescription& camera) {
    for (double d : camera.distortion) {
        if (d != 0)
            return Status(StatusCode::InvalidInput,
                          "camera '" + camera.name +
                              "' has lens distortion; undistorting frames for training is not "
                              "written yet (train on a rig file with distortion: [0, 0, 0, 0, 0] "
                              "only if the frames are already rectified)");
    }
    return Status::ok();
}

core::Result<Keyframe> unposedKeyframe(const core::Image& image, const core::CameraDescription& camera,
                                       int downscale) {
    Keyframe k;
    int w = 0, h = 0;
    auto rgb = planarRgb(image, downscale, w, h);
    if (!rgb.isOk()) return rgb.status();
    k.stampNs = image.header.stamp.nanoseconds();
    k.camera = scaledCamera(camera, downscale);
    if (k.camera.width != w || k.camera.height != h)
        return Status(StatusCode::InvalidInput,
                      camera.topicPrefix + "/image_raw: frames of " + std::to_string(image.width) + " x " +
                          std::to_string(image.height) + " but the rig file says " +
                          std::to_string(camera.width) + " x " + std::to_string(camera.height));
    k.rgb = std::move(rgb).value();
    return k;
}

bool poseKeyframe(Keyframe& frame, const Trajectory& worldFromBody, const Eigen::Isometry3d& bodyFromCamera) {
    // Within a scan period of the LIO's poses (they come at 10 Hz).
    const auto body = interpolatePose(worldFromBody, frame.stampNs, 150'000'000);
    if (!body) return false;
    frame.pose = cameraPoseOf(worldFromOptical(*body, bodyFromCamera));
    return true;
}

core::Result<KeyframeLoad> loadKeyframes(const std::string& sessionDir,
                                         const core::CameraDescription& camera,
                                         const Eigen::Isometry3d& bodyFromCamera,
                                         const Trajectory& worldFromBody,
                                         const KeyframeOptions& options) {
    if (auto s = trainableCamera(camera); !s.isOk()) return s;
    const std::string topic = camera.topicPrefix + "/image_raw";
    KeyframeLoad load;
    size_t seen = 0;
    std::string error;
    const auto onMessage = [&](const core::Message& m) {
        const auto* image = std::get_if<std::shared_ptr<const core::Image>>(&m.payload);
        if (!image || !error.empty() || seen++ % size_t(std::max(options.every, 1)) != 0) return;
        // The trajectory first: a frame outside it is not decoded for nothing.
        Keyframe probe;
        probe.stampNs = (*image)->header.stamp.nanoseconds();
        if (!poseKeyframe(probe, worldFromBody, bodyFromCamera)) return void(++load.outsideTrajectory);
        auto k = unposedKeyframe(**image, camera, options.downscale);
        if (!k.isOk()) return void(error = k.status().message());
        k->pose = probe.pose;
        load.frames.push_back(std::move(k).value());
    };
    auto read = readSession(sessionDir, {topic}, onMessage);
    if (!read.isOk()) return read.status();
    if (!error.empty()) return Status(StatusCode::InvalidInput, error);
    if (seen == 0)
        return Status(StatusCode::NotFound, sessionDir + " has no frames on " + topic +
                                                " (camera '" + camera.name + "' of its rig.yaml)");
    if (load.frames.empty())
        return Status(StatusCode::InvalidInput,
                      "none of the " + std::to_string(seen) + " frames on " + topic +
                          " falls inside the LIO trajectory: run livgm lio on the session first");
    return load;
}

}  // namespace livgm::mapping::gaussians
