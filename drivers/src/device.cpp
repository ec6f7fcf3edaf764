// SPDX-License-Identifier: MIT
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

const char* toString(DeviceState state) {
    switch (state) {
        case DeviceState::Unconfigured:
            return "unconfigured";
        case DeviceState::Configured:
            return "configured";
        case DeviceState::Running:
            return "running";
        case DeviceState::Error:
            return "error";
    }
    return "unknown";
}

}  // namespace livgm::drivers
