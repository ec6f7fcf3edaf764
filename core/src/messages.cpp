// SPDX-License-Identifier: MIT
#include "livgm/core/messages.hpp"

namespace livgm::core {

const Header& Message::header() const {
    return std::visit([](const auto& p) -> const Header& { return p->header; }, payload);
}

}  // namespace livgm::core
