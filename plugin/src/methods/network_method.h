// The network methods' factory, kept apart so that only its translation unit includes libtorch.
#pragma once

#include "tstn/methods/registry.h"

namespace tstn::internal {

// single_frame: the "npt" baseline, which refuses a model with a window or temporal encoder.
TransferMethod::Ptr make_network_method(bool single_frame, const MethodOptions& options);

}  // namespace tstn::internal
