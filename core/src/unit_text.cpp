// SPDX-License-Identifier: MIT
#include "livgm/core/unit_text.hpp"

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <utility>

namespace livgm::core {
namespace {

using UnitTable = std::initializer_list<std::pair<const char*, double>>;

// A non-negative number followed by one of `units` (the first is the unit of a bare number).
// Returns false when the text is anything else.
bool parseScaled(const std::string& text, UnitTable units, double& out) {
    if (text.empty()) return false;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value) || value < 0) return false;
    const std::string unit(end);
    for (const auto& [name, scale] : units) {
        if (unit == name) {
            out = value * scale;
            return out <= 1e18;
        }
    }
    return false;
}

}  // namespace

Result<Duration> parseDuration(const std::string& text) {
    double ns = 0;
    if (!parseScaled(text,
                     {{"", 1e9},
                      {"s", 1e9},
                      {"ms", 1e6},
                      {"us", 1e3},
                      {"m", 60e9},
                      {"min", 60e9},
                      {"h", 3600e9}},
                     ns)) {
        return Status(StatusCode::InvalidInput,
                      "'" + text +
                          "' is not a duration; write a number and a unit, e.g. 10s, "
                          "250ms, 2m or 1h (a bare number means seconds)");
    }
    return Duration(static_cast<int64_t>(std::llround(ns)));
}

Result<uint64_t> parseByteSize(const std::string& text) {
    double bytes = 0;
    if (!parseScaled(text,
                     {{"", 1},
                      {"B", 1},
                      {"kB", 1e3},
                      {"KB", 1e3},
                      {"MB", 1e6},
                      {"GB", 1e9},
                      {"TB", 1e12},
                      {"KiB", 1024.0},
                      {"MiB", 1048576.0},
                      {"GiB", 1073741824.0}},
                     bytes)) {
        return Status(StatusCode::InvalidInput,
                      "'" + text +
                          "' is not a size; write a number and a unit, e.g. 500MB, 2GB or "
                          "512MiB (a bare number means bytes)");
    }
    return static_cast<uint64_t>(std::llround(bytes));
}

}  // namespace livgm::core
