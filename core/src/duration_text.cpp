// SPDX-License-Identifier: MIT
#include "livgm/core/duration_text.hpp"

#include <cmath>
#include <cstdlib>

namespace livgm::core {

Result<Duration> parseDuration(const std::string& text) {
    const auto bad = [&] {
        return Status(StatusCode::InvalidInput,
                      "'" + text +
                          "' is not a duration; write a number and a unit, e.g. 10s, "
                          "250ms, 2m or 1h (a bare number means seconds)");
    };
    if (text.empty()) return bad();
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value) || value < 0) return bad();
    const std::string unit(end);
    double scale = 0;
    if (unit.empty() || unit == "s")
        scale = 1e9;
    else if (unit == "ms")
        scale = 1e6;
    else if (unit == "us")
        scale = 1e3;
    else if (unit == "m" || unit == "min")
        scale = 60e9;
    else if (unit == "h")
        scale = 3600e9;
    else
        return bad();
    const double ns = value * scale;
    if (ns > 1e18) return bad();
    return Duration(static_cast<int64_t>(std::llround(ns)));
}

}  // namespace livgm::core
