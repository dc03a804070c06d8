#include "tstn/network/model/device.h"

#include <torch/cuda.h>

#include "tstn/geometry/core/error.h"

namespace tstn::network {

bool cuda_available() { return torch::cuda::is_available(); }

torch::Device select_device(const std::string& name) {
  if (name == "cpu") return torch::kCPU;
  if (name == "auto") return cuda_available() ? torch::Device(torch::kCUDA, 0) : torch::kCPU;
  if (name.rfind("cuda", 0) != 0) {
    throw InvalidInput("unknown device '" + name + "'", {}, "use cpu, cuda, cuda:N or auto");
  }
  int index = 0;
  if (name.size() > 4) {
    if (name[4] != ':' || name.size() == 5 ||
        name.find_first_not_of("0123456789", 5) != std::string::npos) {
      throw InvalidInput("unknown device '" + name + "'", {}, "use cpu, cuda, cuda:N or auto");
    }
    index = std::stoi(name.substr(5));
  }
  if (!cuda_available()) {
    throw InvalidInput("device '" + name + "' was asked for, but this libtorch has no CUDA "
                       "support or sees no GPU", {},
                       "use --device cpu, or build tstn against a CUDA libtorch");
  }
  if (index >= static_cast<int>(torch::cuda::device_count())) {
    throw InvalidInput("device '" + name + "' does not exist: " +
                       std::to_string(torch::cuda::device_count()) + " CUDA device(s) are visible");
  }
  return torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(index));
}

}  // namespace tstn::network
