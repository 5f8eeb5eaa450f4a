// aegsbfn/hardware.hpp - the portable hardware layer (C++ and Eigen only):
// the JointHardware concept, the loopback adapter, the safety guard and its
// limiter, the fixed-period control loop, the fault injector for tests, and
// the Dynamixel Protocol 2.0 packet codec. The parts that need POSIX are
// included by name where they are used (docs/hardware.md): the driver
// aegsbfn/hardware/dynamixel_bus.hpp with its termios port
// aegsbfn/hardware/serial_port.hpp, and the simulated servo chain on a
// pseudo-terminal aegsbfn/hardware/simulated_dynamixel_chain.hpp.
#pragma once

#include "aegsbfn/hardware/command_limiter.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/dynamixel_protocol.hpp"
#include "aegsbfn/hardware/fault_injecting_joints.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
