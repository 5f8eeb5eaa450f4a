// aegsbfn/growth.hpp - the growth layer: the concept and its policies.
#pragma once

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/allocation_criterion.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/growth/no_growth.hpp"
