// aegsbfn/hardware.hpp - the hardware layer: the JointHardware concept, the
// loopback adapter, the safety guard and its limiter, the fixed-period control
// loop, the fault injector for tests, and the Dynamixel Protocol 2.0 driver
// with its serial port (POSIX). The simulated servo chain for tests is
// aegsbfn/hardware/simulated_dynamixel_chain.hpp (not included here).
#pragma once

#include "aegsbfn/hardware/command_limiter.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/dynamixel_protocol.hpp"
#include "aegsbfn/hardware/fault_injecting_joints.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "aegsbfn/hardware/serial_port.hpp"
