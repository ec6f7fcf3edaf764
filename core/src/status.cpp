// SPDX-License-Identifier: MIT
#include "livgm/core/status.hpp"

namespace livgm::core {

const char* toString(StatusCode code) {
    switch (code) {
        case StatusCode::Ok:
            return "ok";
        case StatusCode::InvalidInput:
            return "invalid input";
        case StatusCode::NotFound:
            return "not found";
        case StatusCode::IoError:
            return "I/O error";
        case StatusCode::Corrupt:
            return "corrupt";
        case StatusCode::Truncated:
            return "truncated";
        case StatusCode::Unavailable:
            return "unavailable";
        case StatusCode::Internal:
            return "internal error";
    }
    return "unknown";
}

}  // namespace livgm::core
