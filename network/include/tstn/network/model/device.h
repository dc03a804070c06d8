// Device selection. Debian's libtorch is CPU-only, so CUDA is chosen only when the linked libtorch
// has it, and asking for it otherwise is a clear error rather than a crash deep inside torch.
#pragma once

#include <string>

#include <torch/types.h>

namespace tstn::network {

// Parses "cpu", "cuda", "cuda:N" or "auto" (CUDA when available, else CPU).
// Throws tstn::InvalidInput for another name, and for CUDA when this libtorch has no CUDA or the
// device index does not exist.
torch::Device select_device(const std::string& name);

// Whether the linked libtorch can run on CUDA here.
bool cuda_available();

}  // namespace tstn::network
