// SPDX-License-Identifier: MIT
#include "train_outputs.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "image_files.hpp"
#include "livgm/mapping/gaussians/gaussian_ply.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"
#include "livgm/mapping/gaussians/train_checkpoint.hpp"
#include "text_output.hpp"

namespace livgm::apps {

namespace g = mapping::gaussians;

void writeBackgroundField(core::JsonWriter& j, const g::GaussianCloud& cloud) {
    j.key("background").beginArray();
    for (float c : cloud.background) j.value(double(c));
    j.endArray();
}

double meanOf(const std::vector<double>& perFrame) {
    return perFrame.empty() ? 0
                            : std::accumulate(perFrame.begin(), perFrame.end(), 0.0) / double(perFrame.size());
}

core::Status writeTrainedMap(const std::string& dir, const TrainedMap& map,
                             const std::function<void(core::JsonWriter&)>& runFields, core::WorkerPool& pool) {
    std::error_code ec;
    std::filesystem::create_directories(dir + "/renders", ec);
    if (ec) return {core::StatusCode::IoError, "cannot create " + dir + "/renders: " + ec.message()};
    if (auto s = g::writeGaussianPly(dir + "/gaussians.ply", map.cloud); !s.isOk()) return s;
    if (auto s = g::writeCheckpoint(dir + "/checkpoint.bin", map.state, map.cloud.size()); !s.isOk()) return s;
    // The first, middle and last held-out views, for a person.
    std::vector<size_t> shown;
    if (!map.heldOut.empty()) shown = {0, map.heldOut.size() / 2, map.heldOut.size() - 1};
    shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
    g::Rasterizer raster(pool);
    for (size_t k = 0; k < shown.size(); ++k) {
        const auto& f = map.heldOut[shown[k]];
        const auto& image = raster.forward(map.cloud, f.camera, f.pose, {});
        const std::string stem = dir + "/renders/held_out_" + std::to_string(k);
        for (const auto& s : {writeRgbPng(stem + "_render.png", f.camera.width, f.camera.height, image.colour.data()),
                              writeRgbPng(stem + "_frame.png", f.camera.width, f.camera.height, f.rgb.data())}) {
            if (!s.isOk()) return s;
        }
    }
    core::JsonWriter j;
    j.beginObject();
    runFields(j);
    writeBackgroundField(j, map.cloud);
    j.key("renders").beginArray();
    for (size_t k = 0; k < shown.size(); ++k)
        j.beginObject()
            .field("render", "renders/held_out_" + std::to_string(k) + "_render.png")
            .field("frame", "renders/held_out_" + std::to_string(k) + "_frame.png")
            .field("psnr_db", map.heldOutPsnr[shown[k]])
            .endObject();
    j.endArray();
    j.key("held_out_psnr_per_frame_db").beginArray();
    for (double p : map.heldOutPsnr) j.value(p);
    j.endArray().key("iterations").beginArray();
    for (const auto& s : map.history)
        j.beginObject()
            .field("iteration", s.iteration)
            .field("loss", s.loss)
            .field("gaussians", uint64_t{s.gaussians})
            .field("ms", s.seconds * 1e3)
            .endObject();
    j.endArray().endObject();
    return writeTextAtomically(dir + "/train_stats.json", j.str());
}

}  // namespace livgm::apps
