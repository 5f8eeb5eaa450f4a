// aegsbfn/aegsbfn.hpp - the whole library without the Simbody bridge: core,
// network, growth, learning, kinematics, hardware and io. Include the
// headers under aegsbfn/simbody/ separately for the Simbody plants.
#pragma once

#include "aegsbfn/core.hpp"
#include "aegsbfn/growth.hpp"
#include "aegsbfn/hardware.hpp"
#include "aegsbfn/io.hpp"
#include "aegsbfn/kinematics.hpp"
#include "aegsbfn/learning.hpp"
#include "aegsbfn/network.hpp"
