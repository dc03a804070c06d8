// Data-parallel training across processes and machines with libtorch's own engine: a c10d process
// group over Gloo (CPU), rendezvous through a TCPStore (host and port) or a FileStore (a shared
// path). Gradients are averaged with bucketed allreduces (whole buckets of up to 25 MB, not one
// call per tensor); parameters are broadcast from rank 0. c10d's headers stay in distributed.cpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "tstn/network/training/process_group.h"

namespace tstn::network {

struct DistributedOptions {
  int world_size = 1;
  int rank = 0;
  // "file:PATH" for a FileStore (a path every rank sees, that does not exist yet), or empty for a
  // TCPStore served by rank 0 at master_addr:master_port.
  std::string rendezvous;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  double timeout_seconds = 300.0;  // rendezvous and every collective; a lost rank ends the run after it
};

// The c10d process group over Gloo, joined at construction.
class GlooProcessGroup final : public ProcessGroup {
 public:
  // Joins the group, and ignores SIGPIPE from then on unless the program has a handler for it (a
  // write to a rank that died would otherwise kill this one). Throws tstn::InvalidInput for bad
  // options and tstn::IoError naming the rendezvous when the other ranks do not all join within
  // the timeout.
  explicit GlooProcessGroup(const DistributedOptions& options);
  ~GlooProcessGroup() override;

  int rank() const override;
  int world_size() const override;
  void average_gradients(const std::vector<torch::Tensor>& parameters) override;
  std::vector<double> average(const std::vector<double>& values) override;
  void broadcast(const std::vector<torch::Tensor>& tensors) override;
  void barrier() override;
  double allreduce_seconds() const override;
  std::int64_t allreduce_calls() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace tstn::network
