// "[2, 5, 3]" for a tensor's shape, for error messages.
#pragma once

#include <string>

#include <torch/types.h>

namespace tstn::network::internal {

inline std::string shape_string(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + "]";
}

}  // namespace tstn::network::internal
