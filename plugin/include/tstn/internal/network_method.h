// The network methods' factory, kept apart so that only its translation unit includes libtorch.
#pragma once

#include "tstn/methods.h"

namespace tstn::internal {

// single_frame: the "npt" baseline, which refuses a model with a window or temporal encoder.
DeformationTransfer::Ptr make_network_method(bool single_frame, const MethodOptions& options);

}  // namespace tstn::internal
