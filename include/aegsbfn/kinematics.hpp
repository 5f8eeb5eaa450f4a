// aegsbfn/kinematics.hpp - the kinematics layer: robot descriptions, serial
// chains, the singularity-robust inverse (eqs. 18-19), position IK and the
// HOAP-1 legs. Eigen only; never includes Simbody.
#pragma once

#include "aegsbfn/kinematics/hoap1_legs.hpp"
#include "aegsbfn/kinematics/position_ik_solver.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "aegsbfn/kinematics/singularity_robust_inverse.hpp"
