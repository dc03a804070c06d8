// Fuzz target: the .npy reader on arbitrary bytes.
#include "fuzz_target.h"
#include "tstn/geometry/io/npz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors([&] { tstn::geometry::parse_npy(tstn::fuzz::bytes_of(data, size), "fuzz.npy"); });
}
