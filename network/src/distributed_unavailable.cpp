// Data-parallel training in a build without Gloo's headers: every entry point says so.
#include "tstn/error.h"
#include "tstn/network/distributed.h"

namespace tstn::network {

struct ProcessGroup::State {};

ProcessGroup::ProcessGroup(const DistributedOptions&) {
  throw Error("this build of tstn has no data-parallel training: Gloo's headers were missing when it was configured",
              {}, "install libgloo-dev (scripts/setup.sh does) and rebuild");
}
ProcessGroup::~ProcessGroup() = default;
int ProcessGroup::rank() const { return 0; }
int ProcessGroup::world_size() const { return 1; }
void ProcessGroup::average_gradients(const std::vector<torch::Tensor>&) {}
std::vector<double> ProcessGroup::average(const std::vector<double>& values) { return values; }
void ProcessGroup::broadcast(const std::vector<torch::Tensor>&) {}
void ProcessGroup::barrier() {}
double ProcessGroup::allreduce_seconds() const { return 0.0; }
std::int64_t ProcessGroup::allreduce_calls() const { return 0; }

}  // namespace tstn::network
