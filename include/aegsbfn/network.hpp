// aegsbfn/network.hpp - the network layer.
#pragma once

#include "aegsbfn/network/gaussian_softmax_network.hpp"
#include "aegsbfn/network/shape_matrix.hpp"
