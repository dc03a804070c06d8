// CPU runtime settings for training and inference. libtorch starts with one intra-op thread, and
// glibc returns every large freed block to the kernel, so each step's big temporaries would come
// back as fresh zeroed pages (docs/design.md, Network, has what that cost).
#pragma once

namespace tstn::network {

// Sets libtorch's intra-op threads (0: one per core), OpenBLAS's to one, and keeps freed memory in
// the process. Returns libtorch's thread count.
int configure_cpu_runtime(int threads);

}  // namespace tstn::network
