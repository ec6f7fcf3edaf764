// SPDX-License-Identifier: MIT
// The standard output of a shell command, for the few system tools we ask (pmc, ip, systemctl,
// timedatectl). The command must be built from checked words only: it goes to /bin/sh.
#pragma once

#include <string>

namespace livgm::core {

// Empty when the command could not be started; trailing newlines removed.
std::string commandOutput(const std::string& command);

}  // namespace livgm::core
