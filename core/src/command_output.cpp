// SPDX-License-Identifier: MIT
#include "livgm/core/command_output.hpp"

#include <array>
#include <cstdio>

namespace livgm::core {

std::string commandOutput(const std::string& command) {
    std::string out;
    if (FILE* p = ::popen(command.c_str(), "r")) {
        std::array<char, 4096> buffer;
        while (size_t n = std::fread(buffer.data(), 1, buffer.size(), p)) out.append(buffer.data(), n);
        ::pclose(p);
    }
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
}

}  // namespace livgm::core
