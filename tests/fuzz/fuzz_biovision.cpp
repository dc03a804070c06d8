// Fuzz target: the Biovision (.bvh) reader on arbitrary text.
#include "fuzz_target.h"
#include "tstn/geometry/motion/biovision.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tstn::fuzz::expect_only_tstn_errors(
      [&] { tstn::geometry::parse_biovision(tstn::fuzz::bytes_of(data, size), "fuzz.bvh"); });
}
