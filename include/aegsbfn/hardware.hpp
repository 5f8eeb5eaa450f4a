// aegsbfn/hardware.hpp - the hardware layer: the JointHardware concept and
// the loopback adapter.
#pragma once

#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
