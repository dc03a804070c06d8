// Fuzz target: the whole checkpoint loader, libtorch's side included (tstn::network::load_model):
// the zip records, the pickled tensors with their storages, offsets and strides, the TorchScript code
// records, the metadata and its checksum, the generator's weights and the rig. libtorch itself is
// not instrumented: no coverage guides the mutations inside its unpickler and zip reader, and its
// own out-of-bounds reads are caught only where they fault. The seeds are small valid models
// (fuzz_checkpoint_seeds).
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "fuzz_target.h"
#include "tstn/network/model/checkpoint.h"

namespace {

// load_model reads a path, so each input goes into one in-memory file of this process's own, read
// through /proc/self/fd: nothing is left on disk, and no other process can share it. -1 when the
// kernel has no memfd.
int input_fd() {
  static const int fd = ::memfd_create("tstn-fuzz-checkpoint", 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = input_fd();
  if (fd < 0 || ::ftruncate(fd, 0) != 0) return 0;  // not the loader's finding
  for (std::size_t written = 0; written < size;) {
    const ssize_t n = ::pwrite(fd, data + written, size - written, static_cast<off_t>(written));
    if (n <= 0) return 0;
    written += static_cast<std::size_t>(n);
  }
  const std::filesystem::path path = "/proc/self/fd/" + std::to_string(fd);
  return tstn::fuzz::expect_only_tstn_errors([&] { tstn::network::load_model(path); });
}
