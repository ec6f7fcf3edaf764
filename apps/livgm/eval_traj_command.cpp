// SPDX-License-Identifier: MIT
// livgm eval traj: an estimated trajectory against the ground truth (both TUM).
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/mapping/eval/trajectory_error.hpp"

namespace livgm::apps {
namespace {

void printText(const mapping::TrajectoryErrors& e) {
    std::printf("%zu of %zu estimated poses matched the ground truth; path %.2f m\n", e.matched,
                e.estimated, e.pathLengthM);
    std::printf("ATE RMSE (SE(3)-aligned):     %.4f m   (max %.4f m)\n", e.ateRmseM, e.ateMaxM);
    std::printf("error from the initial pose:  %.4f m   (max %.4f m, at the end %.4f m)\n",
                e.unalignedRmseM, e.unalignedMaxM, e.finalErrorM);
    for (const auto* r : {&e.rpe1m, &e.rpe10m}) {
        if (r->pairs == 0) {
            std::printf("RPE over %4.0f m:             n/a (the path is shorter)\n", r->distanceM);
        } else {
            std::printf("RPE over %4.0f m:             %.4f m, %.3f deg RMSE (%zu pairs)\n",
                        r->distanceM, r->translationRmseM, r->rotationRmseDeg, r->pairs);
        }
    }
}

void printJson(const mapping::TrajectoryErrors& e) {
    core::JsonWriter j;
    j.beginObject()
        .field("estimated", uint64_t{e.estimated})
        .field("matched", uint64_t{e.matched})
        .field("path_length_m", e.pathLengthM);
    j.field("ate_rmse_m", e.ateRmseM).field("ate_max_m", e.ateMaxM);
    j.field("unaligned_rmse_m", e.unalignedRmseM)
        .field("unaligned_max_m", e.unalignedMaxM)
        .field("final_error_m", e.finalErrorM);
    for (const auto* r : {&e.rpe1m, &e.rpe10m}) {
        j.key(r->distanceM < 5 ? "rpe_1m" : "rpe_10m")
            .beginObject()
            .field("pairs", uint64_t{r->pairs})
            .field("translation_rmse_m", r->translationRmseM)
            .field("rotation_rmse_deg", r->rotationRmseDeg)
            .endObject();
    }
    j.endObject();
    std::cout << j.str();
}

}  // namespace

Command addEvalTrajCommand(CLI::App& app) {
    struct Options {
        std::string gt, est;
        bool json = false;
    };
    auto options = std::make_shared<Options>();
    app.add_option("--gt", options->gt, "Ground truth, TUM (a session's gt/trajectory.tum)")
        ->required();
    app.add_option("--est", options->est, "Estimate, TUM (livgm lio's map/trajectory.tum)")
        ->required();
    app.add_flag("--json", options->json, "Print the errors as JSON");
    return [options] {
        auto gt = mapping::readTumTrajectory(options->gt);
        auto est = gt.isOk() ? mapping::readTumTrajectory(options->est) : gt;
        if (!gt.isOk() || !est.isOk()) {
            std::cerr << "livgm eval traj: " << (gt.isOk() ? est : gt).status().message() << "\n";
            return 2;
        }
        auto errors = mapping::compareTrajectories(gt.value(), est.value());
        if (!errors.isOk()) {
            std::cerr << "livgm eval traj: " << errors.status().message() << "\n";
            return 2;
        }
        options->json ? printJson(errors.value()) : printText(errors.value());
        return 0;
    };
}

}  // namespace livgm::apps
