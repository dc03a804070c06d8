// Fuzz target: the whole checkpoint loader, libtorch's side included (tstn::network::load_model):
// the zip records, the pickled tensors with their storages, offsets and strides, the TorchScript code
// records, the metadata and its checksum, the generator's weights and the rig. Built only where the
// sanitized build has libtorch; its seeds are small valid models (fuzz_checkpoint_seeds).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_target.h"
#include "tstn/network/model/checkpoint.h"

namespace {

// load_model reads a path, so each input is written to one file of this process's own.
const std::filesystem::path& input_file() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("tstn-fuzz-checkpoint-" + std::to_string(::getpid()) + ".pt");
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(input_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) return 0;  // the temporary folder is full: not the loader's finding
  }
  return tstn::fuzz::expect_only_tstn_errors([] { tstn::network::load_model(input_file()); });
}
