#include "tstn/network/model/runtime.h"

#include <dlfcn.h>
#include <malloc.h>

#include <thread>

#include <torch/torch.h>

namespace tstn::network {

int configure_cpu_runtime(int threads) {
  // Large blocks stay on the heap instead of being unmapped and faulted in again every step.
  // glibc caps M_MMAP_THRESHOLD at 32 MiB, below a width-1024 activation (113 MB at N = 6890), so
  // mmap is switched off altogether: measured, a training step went from 43 s to 17 s. Nor is the
  // heap's free top ever given back (-1 disables trimming, mallopt(3)): with a 1 GiB threshold a
  // width-1024 step at N = 6890 still faulted 280k pages back in, 3.4 s of kernel time, and took
  // 9.8 s against 7.2 s without (tstn bench network --breakdown).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_TOP_PAD, 64 * 1024 * 1024);
  // libtorch parallelises over its own threads; OpenBLAS threading underneath them oversubscribes
  // the cores (measured here: 2 + 2 threads ran a step 2.6x slower than 2 + 1). The BLAS is chosen
  // by Debian's alternatives at run time, so its setter is looked up, not linked.
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(n);
  return n;
}

}  // namespace tstn::network
