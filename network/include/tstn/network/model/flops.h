// Floating-point operations of one generator forward pass, counted from the dense layers
// (Linear and LSTM matrix products, 2 flops a multiply-add); the element-wise work is left out, so
// the figure is a slight undercount. For the paper's model at N = 6890, T = 4 it gives the ~330
// GFLOP that docs/design.md states.
#pragma once

#include <cstdint>

#include "tstn/network/model/options.h"

namespace tstn::network {

double generator_forward_flops(const NetworkOptions& options, std::int64_t batch = 1);
double discriminator_forward_flops(const NetworkOptions& options, std::int64_t frames);

}  // namespace tstn::network
