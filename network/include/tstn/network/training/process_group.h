// What data-parallel training needs of a group of processes: gradient and loss averaging and a
// broadcast of the parameters from rank 0. The trainer sees only this interface; the Gloo group
// over libtorch's c10d (tstn/network/distributed/distributed.h) implements it, and a test can fake it.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/types.h>

namespace tstn::network {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  virtual int rank() const = 0;
  virtual int world_size() const = 0;

  // Averages the gradients of `parameters` over the ranks, in place (parameters without a gradient
  // are skipped on every rank alike). Throws tstn::Error when a rank is lost.
  virtual void average_gradients(const std::vector<torch::Tensor>& parameters) = 0;
  // Averages a few numbers (the step's losses) over the ranks.
  virtual std::vector<double> average(const std::vector<double>& values) = 0;
  // Overwrites `tensors` on every rank with rank 0's.
  virtual void broadcast(const std::vector<torch::Tensor>& tensors) = 0;
  virtual void barrier() = 0;

  // Seconds spent in gradient allreduces so far, and how many were run.
  virtual double allreduce_seconds() const = 0;
  virtual std::int64_t allreduce_calls() const = 0;

 protected:
  ProcessGroup() = default;
};

}  // namespace tstn::network
