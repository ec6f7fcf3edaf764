// SPDX-License-Identifier: MIT
#include "genicam_settings.hpp"

#include <cmath>
#include <fmt/format.h>

namespace livgm::drivers::camera {
namespace {

// The entries an enumeration feature offers, "A, B, C", for an error message.
std::string entriesOf(ArvCamera* camera, const char* feature) {
    GError* error = nullptr;
    guint n = 0;
    const char** entries = arv_camera_dup_available_enumerations_as_strings(camera, feature, &n, &error);
    if (error) return "(" + takeError(error) + ")";
    std::string out;
    for (guint i = 0; i < n; ++i) out += (i ? ", " : "") + std::string(entries[i]);
    g_free(entries);
    return out.empty() ? "none" : out;
}

// Applies the settings one feature at a time; the first refusal ends it.
class Applier {
  public:
    Applier(ArvCamera* camera, const core::CameraDescription& d) : camera_(camera), d_(d) {}

    core::Result<AppliedSettings> run() {
        if (!pixelFormat() || !binning() || !region() || !exposure() || !gain() ||
            !whiteBalance() || !acquisition() || !packetSize()) {
            return core::Status(core::StatusCode::InvalidInput, error_);
        }
        GError* error = nullptr;
        out_.payloadBytes = arv_camera_get_payload(camera_, &error);
        if (error) {
            fail("PayloadSize", takeError(error));
            return core::Status(core::StatusCode::Unavailable, error_);
        }
        return out_;
    }

  private:
    bool fail(const std::string& feature, const std::string& what) {
        error_ = fmt::format("camera '{}': {}: {}", d_.name, feature, what);
        return false;
    }
    // False (with the error) when the call before it set one.
    bool ok(GError*& error, const std::string& feature, const std::string& value) {
        if (!error) return true;
        return fail(feature, fmt::format("the camera refused {} ({})", value, takeError(error)));
    }
    void note(const std::string& line) { out_.readBack.push_back(line); }

    bool pixelFormat() {
        const auto wanted = pixelFormatForEncoding(d_.encoding);
        if (!wanted) return fail("PixelFormat", "no GenICam format carries encoding " + d_.encoding);
        if (!arv_camera_is_enumeration_entry_available(camera_, "PixelFormat", wanted->genicam.c_str(), nullptr)) {
            return fail("PixelFormat", fmt::format("{} (for encoding {}) is not offered; this camera offers {}",
                                                   wanted->genicam, d_.encoding, entriesOf(camera_, "PixelFormat")));
        }
        GError* error = nullptr;
        arv_camera_set_pixel_format_from_string(camera_, wanted->genicam.c_str(), &error);
        if (!ok(error, "PixelFormat", wanted->genicam)) return false;
        const char* got = arv_camera_get_pixel_format_as_string(camera_, &error);
        if (!ok(error, "PixelFormat", "a read-back")) return false;
        if (!got || wanted->genicam != got) {
            return fail("PixelFormat", fmt::format("set {} but the camera reads back {}", wanted->genicam, got ? got : "nothing"));
        }
        out_.format = *wanted;
        note("PixelFormat = " + wanted->genicam);
        return true;
    }

    bool binning() {
        const uint32_t b = d_.aravis.binning;
        GError* error = nullptr;
        const bool available = arv_camera_is_binning_available(camera_, &error);
        takeError(error);
        if (!available) {
            if (b != 1) return fail("BinningHorizontal", fmt::format("binning {} asked for, but the camera has no binning", b));
            return true;
        }
        arv_camera_set_binning(camera_, static_cast<gint>(b), static_cast<gint>(b), &error);
        if (!ok(error, "BinningHorizontal/BinningVertical", std::to_string(b))) return false;
        gint dx = 0, dy = 0;
        arv_camera_get_binning(camera_, &dx, &dy, &error);
        if (!ok(error, "Binning", "a read-back")) return false;
        if (dx != static_cast<gint>(b) || dy != static_cast<gint>(b)) {
            return fail("Binning", fmt::format("set {0}x{0} but the camera reads back {1}x{2}", b, dx, dy));
        }
        note(fmt::format("Binning = {}x{}", dx, dy));
        return true;
    }

    bool region() {
        GError* error = nullptr;
        gint wMin = 0, wMax = 0, hMin = 0, hMax = 0;
        arv_camera_get_width_bounds(camera_, &wMin, &wMax, &error);
        if (!ok(error, "Width", "its bounds")) return false;
        arv_camera_get_height_bounds(camera_, &hMin, &hMax, &error);
        if (!ok(error, "Height", "its bounds")) return false;
        const auto x = static_cast<gint>(d_.aravis.offsetX), y = static_cast<gint>(d_.aravis.offsetY);
        const auto w = static_cast<gint>(d_.width), h = static_cast<gint>(d_.height);
        if (w < wMin || w > wMax) return fail("Width", fmt::format("{} is outside what the camera allows ({} to {})", w, wMin, wMax));
        if (h < hMin || h > hMax) return fail("Height", fmt::format("{} is outside what the camera allows ({} to {})", h, hMin, hMax));
        arv_camera_set_region(camera_, x, y, w, h, &error);
        if (!ok(error, "OffsetX/OffsetY/Width/Height", fmt::format("{}x{} at ({}, {})", w, h, x, y))) return false;
        gint gx = 0, gy = 0, gw = 0, gh = 0;
        arv_camera_get_region(camera_, &gx, &gy, &gw, &gh, &error);
        if (!ok(error, "Width/Height", "a read-back")) return false;
        if (gx != x || gy != y || gw != w || gh != h) {
            // A camera rounds a region to its increments: say what it made of it.
            return fail("OffsetX/OffsetY/Width/Height",
                        fmt::format("set {}x{} at ({}, {}) but the camera made it {}x{} at ({}, {}); "
                                    "choose values on its increments", w, h, x, y, gw, gh, gx, gy));
        }
        out_.width = static_cast<uint32_t>(gw), out_.height = static_cast<uint32_t>(gh);
        note(fmt::format("Region = {}x{} at ({}, {})", gw, gh, gx, gy));
        return true;
    }

    bool exposure() {
        GError* error = nullptr;
        double lo = 0, hi = 0;
        arv_camera_get_exposure_time_bounds(camera_, &lo, &hi, &error);
        if (!ok(error, "ExposureTime", "its bounds")) return false;
        const double us = d_.exposureUs;
        if (us < lo || us > hi) {
            return fail("ExposureTime", fmt::format("{} us is outside what the camera allows ({} to {} us)", us, lo, hi));
        }
        arv_camera_set_exposure_time(camera_, us, &error);
        if (!ok(error, "ExposureTime", fmt::format("{} us", us))) return false;
        const double got = arv_camera_get_exposure_time(camera_, &error);
        if (!ok(error, "ExposureTime", "a read-back")) return false;
        // Cameras quantise exposure to a line time; more than 1 % off is not that.
        if (std::abs(got - us) > 0.01 * us + 1) {
            return fail("ExposureTime", fmt::format("set {} us but the camera reads back {} us", us, got));
        }
        note(fmt::format("ExposureTime = {} us", got));
        return true;
    }

    bool gain() {
        if (d_.aravis.gain < 0) return true;
        GError* error = nullptr;
        const bool available = arv_camera_is_gain_available(camera_, &error);
        takeError(error);
        if (!available) return fail("Gain", "the rig sets a gain but the camera has neither Gain nor GainRaw");
        double lo = 0, hi = 0;
        arv_camera_get_gain_bounds(camera_, &lo, &hi, &error);
        if (!ok(error, "Gain", "its bounds")) return false;
        if (d_.aravis.gain < lo || d_.aravis.gain > hi) {
            return fail("Gain", fmt::format("{} is outside what the camera allows ({} to {})", d_.aravis.gain, lo, hi));
        }
        arv_camera_set_gain(camera_, d_.aravis.gain, &error);
        if (!ok(error, "Gain", std::to_string(d_.aravis.gain))) return false;
        const double got = arv_camera_get_gain(camera_, &error);
        if (!ok(error, "Gain", "a read-back")) return false;
        note(fmt::format("Gain = {}", got));
        return true;
    }

    bool whiteBalance() {
        if (d_.aravis.whiteBalance.empty()) return true;
        if (!arv_camera_is_feature_available(camera_, "BalanceWhiteAuto", nullptr)) {
            note("BalanceWhiteAuto: not on this camera, left as it is");
            return true;
        }
        const std::string value = d_.aravis.whiteBalance == "off"    ? "Off"
                                  : d_.aravis.whiteBalance == "once" ? "Once"
                                                                     : "Continuous";
        GError* error = nullptr;
        arv_camera_set_string(camera_, "BalanceWhiteAuto", value.c_str(), &error);
        if (error) {
            return fail("BalanceWhiteAuto", fmt::format("the camera refused {} ({}); it offers {}", value,
                                                        takeError(error), entriesOf(camera_, "BalanceWhiteAuto")));
        }
        note("BalanceWhiteAuto = " + value);
        return true;
    }

    bool acquisition() {
        GError* error = nullptr;
        arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
        if (!ok(error, "AcquisitionMode", "Continuous")) return false;
        const std::string& trigger = d_.aravis.trigger;
        if (trigger == "free") {
            arv_camera_clear_triggers(camera_, &error);
            if (!ok(error, "TriggerMode", "Off")) return false;
            if (!arv_camera_is_frame_rate_available(camera_, nullptr)) {
                note("AcquisitionFrameRate: not on this camera; it runs at its own rate");
                return true;
            }
            double lo = 0, hi = 0;
            arv_camera_get_frame_rate_bounds(camera_, &lo, &hi, &error);
            if (!ok(error, "AcquisitionFrameRate", "its bounds")) return false;
            if (d_.rateHz < lo || d_.rateHz > hi) {
                return fail("AcquisitionFrameRate",
                            fmt::format("{} Hz is outside what the camera allows at these settings ({} to {} Hz)", d_.rateHz, lo, hi));
            }
            arv_camera_set_frame_rate(camera_, d_.rateHz, &error);
            if (!ok(error, "AcquisitionFrameRate", fmt::format("{} Hz", d_.rateHz))) return false;
            const double got = arv_camera_get_frame_rate(camera_, &error);
            if (!ok(error, "AcquisitionFrameRate", "a read-back")) return false;
            if (std::abs(got - d_.rateHz) > 0.01 * d_.rateHz) {
                return fail("AcquisitionFrameRate", fmt::format("set {} Hz but the camera reads back {} Hz", d_.rateHz, got));
            }
            note(fmt::format("TriggerMode = Off, AcquisitionFrameRate = {} Hz", got));
            return true;
        }
        const char* source = trigger == "software" ? "Software" : "Line0";
        if (!arv_camera_is_enumeration_entry_available(camera_, "TriggerSource", source, nullptr)) {
            return fail("TriggerSource", fmt::format("{} is not offered; this camera offers {}", source,
                                                     entriesOf(camera_, "TriggerSource")));
        }
        // FrameStart, TriggerMode On, RisingEdge where the camera has it, the source.
        arv_camera_set_trigger(camera_, source, &error);
        if (!ok(error, "TriggerSelector/TriggerMode/TriggerSource", source)) return false;
        const char* gotSource = arv_camera_get_trigger_source(camera_, &error);
        if (!ok(error, "TriggerSource", "a read-back")) return false;
        const char* gotMode = arv_camera_get_string(camera_, "TriggerMode", &error);
        if (!ok(error, "TriggerMode", "a read-back")) return false;
        if (!gotSource || std::string(gotSource) != source || !gotMode || std::string(gotMode) != "On") {
            return fail("TriggerSource", fmt::format("set {} with TriggerMode On but the camera reads back {} with {}",
                                                     source, gotSource ? gotSource : "nothing", gotMode ? gotMode : "nothing"));
        }
        note(fmt::format("TriggerSelector = FrameStart, TriggerMode = On, TriggerSource = {}", source));
        return true;
    }

    bool packetSize() {
        if (!arv_camera_is_gv_device(camera_)) return true;
        GError* error = nullptr;
        if (d_.aravis.packetSize == 0) {
            arv_camera_gv_auto_packet_size(camera_, &error);
            if (!ok(error, "GevSCPSPacketSize", "a negotiated size")) return false;
        } else {
            arv_camera_gv_set_packet_size(camera_, static_cast<gint>(d_.aravis.packetSize), &error);
            if (!ok(error, "GevSCPSPacketSize", std::to_string(d_.aravis.packetSize))) return false;
        }
        const guint got = arv_camera_gv_get_packet_size(camera_, &error);
        if (!ok(error, "GevSCPSPacketSize", "a read-back")) return false;
        note(fmt::format("GevSCPSPacketSize = {} bytes", got));
        return true;
    }

    ArvCamera* camera_;
    const core::CameraDescription& d_;
    AppliedSettings out_;
    std::string error_;
};

}  // namespace

std::string takeError(GError*& error) {
    if (!error) return {};
    std::string message = error->message ? error->message : "unknown Aravis error";
    g_clear_error(&error);
    return message;
}

core::Result<AppliedSettings> applySettings(ArvCamera* camera,
                                            const core::CameraDescription& description) {
    return Applier(camera, description).run();
}

}  // namespace livgm::drivers::camera
