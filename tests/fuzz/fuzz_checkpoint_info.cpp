// Fuzz target: the checkpoint metadata codec (tstn/network/model/checkpoint_info.h), which needs no
// libtorch, on arbitrary text; a decoded result must encode again.
#include "fuzz_target.h"
#include "tstn/network/model/checkpoint_info.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] {
    const auto info = tstn::network::decode_checkpoint_info(tstn::fuzz::bytes_of(data, size), "fuzz.pt");
    tstn::network::encode_checkpoint_info(info);
  });
}
