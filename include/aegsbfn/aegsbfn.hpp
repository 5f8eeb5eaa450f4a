// aegsbfn/aegsbfn.hpp - the umbrella header: the whole library except the
// Simbody bridge (include aegsbfn/simbody/... for that).
#pragma once

#include "aegsbfn/core.hpp"
#include "aegsbfn/growth.hpp"
#include "aegsbfn/network.hpp"
