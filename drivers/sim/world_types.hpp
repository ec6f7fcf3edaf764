// SPDX-License-Identifier: MIT
// The synthetic world's types under the names the simulated twins use.
#pragma once

#include "livgm/sim/world.hpp"

namespace livgm::drivers::sim {

using World = ::livgm::sim::World;
using RigPose = ::livgm::sim::RigPose;
using BodyMotion = ::livgm::sim::BodyMotion;
using SurfaceHit = ::livgm::sim::SurfaceHit;
using ::livgm::sim::toIsometry;

}  // namespace livgm::drivers::sim
