// aegsbfn/core.hpp - the core layer: aliases, dimensions, random streams, errors,
// how a learner builds its policies.
#pragma once

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/dimension.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/policy_params.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/core/version.hpp"
