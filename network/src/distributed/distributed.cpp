// The one translation unit with c10d's headers.
#include "tstn/network/distributed/distributed.h"

#include <signal.h>

#include <chrono>
#include <csignal>
#include <string>

#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <torch/torch.h>

#include "tstn/geometry/core/error.h"

namespace tstn::network {
namespace {

constexpr std::int64_t kBucketBytes = 25 * 1024 * 1024;  // PyTorch DDP's default bucket size

std::string where(const DistributedOptions& o) {
  return o.rendezvous.empty() ? "tcp://" + o.master_addr + ":" + std::to_string(o.master_port) : o.rendezvous;
}

}  // namespace

struct GlooProcessGroup::State {
  DistributedOptions options;
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  double allreduce_seconds = 0.0;
  std::int64_t allreduce_calls = 0;

  // Runs a collective and waits for it. A lost rank surfaces as c10::Error (a timeout) or as Gloo's
  // own exceptions (a connection reset), from the call or from the wait.
  template <typename Collective>
  void run(Collective&& collective, const char* what) {
    try {
      collective()->wait();
    } catch (const c10::Error& e) {
      lost(what, e.what_without_backtrace());
    } catch (const std::exception& e) {
      lost(what, e.what());
    }
  }
  [[noreturn]] void lost(const char* what, const std::string& detail) const {
    throw IoError("rank " + std::to_string(options.rank) + " of " + std::to_string(options.world_size) + ": " + what +
                    " failed: another rank is gone or did not answer within " +
                    std::to_string(static_cast<int>(options.timeout_seconds)) + " s (" + detail + ")",
                {}, "the last checkpoint written by rank 0 is complete; restart every rank with --resume");
  }
};

GlooProcessGroup::GlooProcessGroup(const DistributedOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = options;
  if (options.world_size < 1 || options.rank < 0 || options.rank >= options.world_size) {
    throw InvalidInput("rank " + std::to_string(options.rank) + " is outside a world of " +
                       std::to_string(options.world_size), {}, "give 0 <= --rank < --world-size");
  }
  if (!(options.timeout_seconds > 0)) throw InvalidInput("the distributed timeout must be positive");
  // Gloo writes to its peers' sockets without MSG_NOSIGNAL: a write to a rank that has died raises
  // SIGPIPE, whose default action kills this rank too before Gloo can report the lost peer.
  // Python, where PyTorch usually runs, ignores SIGPIPE from the start; do the same unless the host
  // program has chosen a handler.
  struct sigaction current {};
  if (sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) std::signal(SIGPIPE, SIG_IGN);
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(1000.0 * options.timeout_seconds));
  try {
    if (options.rendezvous.rfind("file:", 0) == 0) {
      s.store = c10::make_intrusive<c10d::FileStore>(options.rendezvous.substr(5), options.world_size);
    } else if (options.rendezvous.empty()) {
      if (options.master_port <= 0 || options.master_port > 65535) {
        throw InvalidInput("--master-port must be in 1..65535, got " + std::to_string(options.master_port));
      }
      c10d::TCPStoreOptions tcp;
      tcp.port = static_cast<std::uint16_t>(options.master_port);
      tcp.isServer = options.rank == 0;
      tcp.numWorkers = options.world_size;
      tcp.waitWorkers = true;
      tcp.timeout = timeout;
      s.store = c10::make_intrusive<c10d::TCPStore>(options.master_addr, tcp);
    } else {
      throw InvalidInput("unknown rendezvous \"" + options.rendezvous + "\"", {},
                         "use file:PATH, or --master-addr and --master-port");
    }
    s.store->setTimeout(timeout);
    auto gloo = c10d::ProcessGroupGloo::Options::create();
    gloo->timeout = timeout;
    const std::string host = options.rendezvous.empty() && options.master_addr != "127.0.0.1" &&
                                     options.master_addr != "localhost"
                                 ? ""  // let Gloo pick this machine's interface
                                 : "127.0.0.1";
    gloo->devices.push_back(host.empty() ? c10d::ProcessGroupGloo::createDefaultDevice()
                                         : c10d::ProcessGroupGloo::createDeviceForHostname(host));
    s.group = c10::make_intrusive<c10d::ProcessGroupGloo>(c10::make_intrusive<c10d::PrefixStore>("tstn", s.store),
                                                          options.rank, options.world_size, gloo);
  } catch (const c10::Error& e) {
    throw IoError("rank " + std::to_string(options.rank) + " could not join the " + std::to_string(options.world_size) +
                    "-rank group at " + where(options) + " within " +
                    std::to_string(static_cast<int>(options.timeout_seconds)) + " s: " + e.what_without_backtrace(),
                {}, "start every rank with the same --world-size and rendezvous, or raise --timeout");
  } catch (const std::exception& e) {
    throw IoError("rank " + std::to_string(options.rank) + " could not join the group at " + where(options) + ": " +
                e.what());
  }
}

GlooProcessGroup::~GlooProcessGroup() = default;

int GlooProcessGroup::rank() const { return state_->options.rank; }
int GlooProcessGroup::world_size() const { return state_->options.world_size; }
double GlooProcessGroup::allreduce_seconds() const { return state_->allreduce_seconds; }
std::int64_t GlooProcessGroup::allreduce_calls() const { return state_->allreduce_calls; }

void GlooProcessGroup::average_gradients(const std::vector<torch::Tensor>& parameters) {
  State& s = *state_;
  const auto start = std::chrono::steady_clock::now();
  std::vector<torch::Tensor> grads;
  for (const auto& p : parameters) {
    if (p.grad().defined()) grads.push_back(p.grad());
  }
  // Buckets of consecutive gradients, each flattened into one buffer and reduced in one call.
  std::size_t first = 0;
  while (first < grads.size()) {
    std::size_t last = first;
    std::int64_t bytes = 0;
    while (last < grads.size() && (last == first || bytes + grads[last].nbytes() <= kBucketBytes)) {
      bytes += static_cast<std::int64_t>(grads[last].nbytes());
      ++last;
    }
    std::vector<torch::Tensor> bucket(grads.begin() + static_cast<std::ptrdiff_t>(first),
                                      grads.begin() + static_cast<std::ptrdiff_t>(last));
    std::vector<torch::Tensor> flat{torch::cat([&] {
      std::vector<torch::Tensor> views;
      for (const auto& g : bucket) views.push_back(g.reshape({-1}));
      return views;
    }())};
    s.run([&] { return s.group->allreduce(flat); }, "a gradient allreduce");
    flat[0].div_(s.options.world_size);
    std::int64_t offset = 0;
    for (auto& g : bucket) {
      const std::int64_t n = g.numel();
      g.copy_(flat[0].slice(0, offset, offset + n).view_as(g));
      offset += n;
    }
    ++s.allreduce_calls;
    first = last;
  }
  s.allreduce_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<double> GlooProcessGroup::average(const std::vector<double>& values) {
  std::vector<torch::Tensor> t{torch::tensor(values, torch::kFloat64)};
  state_->run([&] { return state_->group->allreduce(t); }, "a loss allreduce");
  t[0].div_(state_->options.world_size);
  return std::vector<double>(t[0].data_ptr<double>(), t[0].data_ptr<double>() + t[0].numel());
}

void GlooProcessGroup::broadcast(const std::vector<torch::Tensor>& tensors) {
  for (const auto& tensor : tensors) {
    std::vector<torch::Tensor> t{tensor.detach()};
    state_->run([&] { return state_->group->broadcast(t); }, "a parameter broadcast");
  }
}

void GlooProcessGroup::barrier() {
  state_->run([&] { return state_->group->barrier(); }, "a barrier");
}

}  // namespace tstn::network
