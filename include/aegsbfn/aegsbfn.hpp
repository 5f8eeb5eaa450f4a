// aegsbfn/aegsbfn.hpp - the whole library without the Simbody bridge: core,
// network, growth, learning and, once they exist, the kinematics, hardware
// and io layers. Include aegsbfn/simbody/simbody.hpp separately for Simbody.
#pragma once

#include "aegsbfn/core.hpp"
#include "aegsbfn/growth.hpp"
#include "aegsbfn/learning.hpp"
#include "aegsbfn/network.hpp"

#if __has_include("aegsbfn/kinematics.hpp")
#include "aegsbfn/kinematics.hpp"
#endif
#if __has_include("aegsbfn/hardware.hpp")
#include "aegsbfn/hardware.hpp"
#endif
#if __has_include("aegsbfn/io.hpp")
#include "aegsbfn/io.hpp"
#endif
