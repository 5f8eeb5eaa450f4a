// aegsbfn/hardware.hpp - the hardware layer: the JointHardware concept, the
// loopback adapter, the safety guard and its limiter, the fixed-period control
// loop, the fault injector for tests.
#pragma once

#include "aegsbfn/hardware/command_limiter.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/fault_injecting_joints.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
