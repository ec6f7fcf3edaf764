// SPDX-License-Identifier: MIT
// livgm eval map SESSION: how good a trained Gaussian map is, as the paper's Tables I-III score
// it. Interpolation: the held-out camera frames (every 8th, as livgm train holds them out).
// Extrapolation: poses off the walk (0.5 m sideways, 0.3 m up, 15 degrees either way) whose true
// images the synthetic world renders. Geometry: the Gaussians' centres, moved into the ground
// truth's frame by the trajectory alignment, against gt/structure.ply. Writes map/report.json
// and map/report.html (with the renders beside the truth in map/eval/).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <thread>

#include "commands.hpp"
#include "image_files.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/simulated_camera.hpp"
#include "livgm/mapping/eval/image_metrics.hpp"
#include "livgm/mapping/eval/point_cloud_metrics.hpp"
#include "livgm/mapping/eval/structure_points.hpp"
#include "livgm/mapping/eval/trajectory_error.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"
#include "livgm/mapping/gaussians/gaussian_ply.hpp"
#include "livgm/mapping/gaussians/keyframes.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"
#include "livgm/sim/world.hpp"
#include "map_report_page.hpp"
#include "scene_of_session.hpp"
#include "text_output.hpp"
#include "train_outputs.hpp"

namespace livgm::apps {
namespace {

namespace g = mapping::gaussians;

struct EvalMapOptions {
    std::string session, map;
    int downscale = 2, holdOutEvery = 8, extrapolateEvery = 4;
    double thresholdM = 0.05;
    size_t emdPoints = 500, geometryPoints = 100000;
    bool json = false;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
};

struct ViewScore {
    std::string kind;  // interpolation, or the offset of an extrapolation
    int64_t stampNs = 0;
    double psnr = 0, ssim = 0;
    std::string render, truth;  // image files, relative to the map folder ("" if not kept)
};

ViewScore view(std::string kind, int64_t stampNs) {
    ViewScore v;
    v.kind = std::move(kind), v.stampNs = stampNs;
    return v;
}

int fail(int code, const std::string& message) {
    std::cerr << "livgm eval map: " << message << "\n";
    return code;
}

// The offsets of the extrapolated views, in the body frame (x forward, y left, z up).
struct Offset {
    const char* name;
    Eigen::Isometry3d bodyFromOffset;
};

std::vector<Offset> extrapolationOffsets() {
    const auto shift = [](double x, double y, double z) {
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.translation() = Eigen::Vector3d(x, y, z);
        return t;
    };
    const auto yaw = [](double deg) {
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.linear() = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        return t;
    };
    return {{"0.5 m sideways", shift(0, 0.5, 0)}, {"0.3 m up", shift(0, 0, 0.3)},
            {"15 deg left", yaw(15)}, {"15 deg right", yaw(-15)}};
}

mapping::FloatImage floatImage(const g::PinholeCamera& c, const std::vector<float>& planar) {
    mapping::FloatImage image{c.width, c.height, 3, planar};
    for (auto& v : image.data) v = std::clamp(v, 0.0f, 1.0f);
    return image;
}

double mean(const std::vector<ViewScore>& v, double ViewScore::* field) {
    if (v.empty()) return 0;
    double sum = 0;
    for (const auto& s : v) sum += s.*field;
    return sum / double(v.size());
}

int evalMap(const EvalMapOptions& o) {
    const std::string map = o.map.empty() ? o.session + "/map" : o.map;
    auto rig = core::loadRigDescription(o.session + "/rig.yaml");
    if (!rig.isOk()) return fail(2, rig.status().message() + " (pass a session folder)");
    if (rig->cameras.empty()) return fail(2, o.session + "/rig.yaml has no camera");
    const auto& camera = rig->cameras.front();
    if (!camera.extrinsic.given) return fail(2, "camera '" + camera.name + "' in rig.yaml has no extrinsic");
    auto cloud = g::readGaussianPly(map + "/gaussians.ply");
    if (!cloud.isOk()) return fail(2, cloud.status().message() + " (run livgm train " + o.session + " first)");
    // A case's folder (livgm train --case all) holds no trajectory: the session's map has it.
    const std::string trajectoryFile = std::filesystem::exists(map + "/trajectory.tum")
                                           ? map + "/trajectory.tum"
                                           : o.session + "/map/trajectory.tum";
    auto estimate = mapping::readTumTrajectory(trajectoryFile);
    if (!estimate.isOk()) return fail(2, estimate.status().message() + " (run livgm lio " + o.session + " first)");
    auto truthPath = mapping::readTumTrajectory(o.session + "/gt/trajectory.tum");
    if (!truthPath.isOk()) return fail(2, truthPath.status().message() + " (a simulated session has gt/)");
    auto scene = sceneOfSession(o.session);
    if (!scene.isOk()) return fail(2, scene.status().message());
    auto structure = mapping::readStructurePoints(o.session + "/gt/structure.ply");
    if (!structure.isOk()) return fail(2, structure.status().message());
    auto errors = mapping::compareTrajectories(truthPath.value(), estimate.value());
    if (!errors.isOk()) return fail(2, errors.status().message());
    const Eigen::Isometry3d truthFromEstimate = errors->alignment;
    const Eigen::Isometry3d bodyFromCamera = sim::toIsometry(camera.extrinsic);

    g::KeyframeOptions ko;
    ko.downscale = o.downscale;
    auto frames = g::loadKeyframes(o.session, camera, bodyFromCamera, estimate.value(), ko);
    if (!frames.isOk()) return fail(2, frames.status().message());
    core::WorldDescription world = rig->world;
    world.scene = scene.value();
    auto truthView = drivers::SimulatedView::create(camera, world);
    if (!truthView.isOk()) return fail(2, truthView.status().message());

    core::WorkerPool pool(o.threads);
    g::Rasterizer raster(pool);
    std::error_code ec;
    std::filesystem::create_directories(map + "/eval", ec);
    std::vector<ViewScore> interpolation, extrapolation;
    const auto score = [&](const g::Keyframe& f, const g::CameraPose& pose, const std::vector<float>& truth,
                           ViewScore s, bool keep, const std::string& stem) -> core::Status {
        const auto& image = raster.forward(cloud.value(), f.camera, pose, {});
        const auto a = floatImage(f.camera, image.colour), b = floatImage(f.camera, truth);
        auto p = mapping::psnr(a, b);
        auto q = mapping::ssim(a, b);
        if (!p.isOk()) return p.status();
        if (!q.isOk()) return q.status();
        s.psnr = p.value(), s.ssim = q.value();
        if (keep) {
            s.render = "eval/" + stem + "_render.png", s.truth = "eval/" + stem + "_truth.png";
            for (auto st : {writeRgbPng(map + "/" + s.render, f.camera.width, f.camera.height, image.colour.data()),
                            writeRgbPng(map + "/" + s.truth, f.camera.width, f.camera.height, truth.data())})
                if (!st.isOk()) return st;
        }
        (s.kind == "interpolation" ? interpolation : extrapolation).push_back(s);
        return core::Status::ok();
    };
    const auto offsets = extrapolationOffsets();
    size_t heldOut = 0;
    for (size_t i = 0; i < frames->frames.size(); i += size_t(std::max(o.holdOutEvery, 1)), ++heldOut) {
        const auto& f = frames->frames[i];
        const bool keep = heldOut % 8 == 0;  // a few of each for the page
        if (auto s = score(f, f.pose, f.rgb, view("interpolation", f.stampNs), keep, "interp_" + std::to_string(heldOut));
            !s.isOk())
            return fail(1, s.message());
        if (heldOut % size_t(std::max(o.extrapolateEvery, 1)) != 0) continue;
        const auto estBody = mapping::interpolatePose(estimate.value(), f.stampNs, 150'000'000);
        const auto trueBody = mapping::interpolatePose(truthPath.value(), f.stampNs, 150'000'000);
        if (!estBody || !trueBody) continue;
        for (size_t k = 0; k < offsets.size(); ++k) {
            const Eigen::Isometry3d trueAt = *trueBody * offsets[k].bodyFromOffset;
            auto truthImage = truthView.value()->render(trueAt);
            int w = 0, h = 0;
            auto truthRgb = g::planarRgb(*truthImage, o.downscale, w, h);
            if (!truthRgb.isOk()) return fail(1, truthRgb.status().message());
            const auto pose = g::cameraPoseOf(g::worldFromOptical(*estBody * offsets[k].bodyFromOffset, bodyFromCamera));
            const std::string stem = "extrap_" + std::to_string(heldOut) + "_" + std::to_string(k);
            if (auto s = score(f, pose, truthRgb.value(), view(offsets[k].name, f.stampNs), keep, stem); !s.isOk())
                return fail(1, s.message());
        }
    }

    // Geometry: every Gaussian centre, in the truth's frame, against the true surfaces.
    std::vector<Eigen::Vector3f> centres;
    const auto& c = cloud.value();
    const size_t stride = std::max<size_t>(1, c.size() / o.geometryPoints);
    for (size_t i = 0; i < c.size(); i += stride)
        centres.push_back((truthFromEstimate * Eigen::Vector3d(c.mean[0][i], c.mean[1][i], c.mean[2][i])).cast<float>());
    std::vector<Eigen::Vector3f> truthPoints;
    const size_t truthStride = std::max<size_t>(1, structure->size() / o.geometryPoints);
    for (size_t i = 0; i < structure->size(); i += truthStride) truthPoints.push_back((*structure)[i]);
    const auto geometry = mapping::comparePointClouds(centres, truthPoints, o.thresholdM, o.emdPoints, 1);

    core::JsonWriter j;
    j.beginObject()
        .field("session", o.session)
        .field("gaussians", uint64_t{c.size()})
        .field("downscale", o.downscale)
        .field("trajectory_ate_m", errors->ateRmseM);
    writeBackgroundField(j, c);
    const auto summary = [&](const char* key, const std::vector<ViewScore>& v) {
        j.key(key)
            .beginObject()
            .field("views", uint64_t{v.size()})
            .field("psnr_db", mean(v, &ViewScore::psnr))
            .field("ssim", mean(v, &ViewScore::ssim))
            .endObject();
    };
    summary("interpolation", interpolation);
    summary("extrapolation", extrapolation);
    j.key("extrapolation_by_offset").beginArray();
    for (const auto& off : offsets) {
        std::vector<ViewScore> these;
        for (const auto& s : extrapolation)
            if (s.kind == off.name) these.push_back(s);
        j.beginObject()
            .field("offset", off.name)
            .field("views", uint64_t{these.size()})
            .field("psnr_db", mean(these, &ViewScore::psnr))
            .field("ssim", mean(these, &ViewScore::ssim))
            .endObject();
    }
    j.endArray();
    j.key("geometry")
        .beginObject()
        .field("map_points", uint64_t{geometry.mapPoints})
        .field("true_points", uint64_t{geometry.truePoints})
        .field("map_to_truth_m", geometry.mapToTruthM)
        .field("truth_to_map_m", geometry.truthToMapM)
        .field("chamfer_m", geometry.chamferM)
        .field("threshold_m", geometry.thresholdM)
        .field("precision", geometry.precision)
        .field("recall", geometry.recall)
        .field("f_score", geometry.fScore)
        .field("emd_points", uint64_t{geometry.emdPoints})
        .field("emd_m", geometry.emdM)
        .endObject();
    j.key("views").beginArray();
    for (const auto* list : {&interpolation, &extrapolation})
        for (const auto& s : *list)
            j.beginObject()
                .field("kind", s.kind)
                .field("stamp_ns", s.stampNs)
                .field("psnr_db", s.psnr)
                .field("ssim", s.ssim)
                .field("render", s.render)
                .field("truth", s.truth)
                .endObject();
    j.endArray().endObject();
    const std::string report = j.str();
    for (const auto& [file, text] :
         {std::pair{map + "/report.json", report},
          std::pair{map + "/report.html", pageWithData(mapReportPageTemplate(), "/*LIVGM_MAP_REPORT_DATA*/", report)}})
        if (auto s = writeTextAtomically(file, text); !s.isOk()) return fail(1, s.message());
    spdlog::info("eval map: interpolation {:.2f} dB / SSIM {:.3f} ({} views), extrapolation {:.2f} dB / {:.3f} "
                 "({} views); Chamfer {:.3f} m, F-score@{:.0f}cm {:.3f}, EMD {:.3f} m; {}/report.html",
                 mean(interpolation, &ViewScore::psnr), mean(interpolation, &ViewScore::ssim), interpolation.size(),
                 mean(extrapolation, &ViewScore::psnr), mean(extrapolation, &ViewScore::ssim), extrapolation.size(),
                 geometry.chamferM, o.thresholdM * 100, geometry.fScore, geometry.emdM, map);
    if (o.json) std::cout << report << "\n";
    else std::cout << map << "/report.html\n";
    return 0;
}

}  // namespace

Command addEvalMapCommand(CLI::App& app) {
    auto o = std::make_shared<EvalMapOptions>();
    app.add_option("session", o->session, "A simulated session mapped by livgm lio and livgm train")->required();
    app.add_option("--map", o->map,
                   "Map folder (default SESSION/map): gaussians.ply, and trajectory.tum (else SESSION/map's)");
    app.add_option("--downscale", o->downscale, "The size livgm train used (its --downscale)")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    app.add_option("--hold-out-every", o->holdOutEvery, "The frames livgm train held out (its --hold-out-every)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--extrapolate-every", o->extrapolateEvery,
                   "Off-walk views at every n-th held-out frame (four offsets each)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--threshold", o->thresholdM, "F-score distance, metres")->check(CLI::Range(0.001, 1.0))->capture_default_str();
    app.add_option("--emd-points", o->emdPoints, "Points of each cloud in the earth mover's matching (O(n^3))")
        ->check(CLI::Range(size_t(10), size_t(3000)))
        ->capture_default_str();
    app.add_option("--threads", o->threads)->check(CLI::Range(1u, 256u));
    app.add_flag("--json", o->json, "Print the report as JSON on stdout");
    app.footer(
        "Interpolation: PSNR and SSIM on the held-out frames. Extrapolation: views 0.5 m sideways, "
        "0.3 m up and 15 degrees either way of the walk, against the synthetic world's own images "
        "there. Geometry: Chamfer distance, F-score and EMD of the Gaussian centres against "
        "gt/structure.ply, after the trajectory's SE(3) alignment. Simulated sessions only.");
    return [o] { return evalMap(*o); };
}

}  // namespace livgm::apps
